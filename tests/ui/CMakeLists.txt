# Qt Test programs of ui/, label "ui". They open real windows and render with OpenGL, so they
# run under Xvfb (`xvfb-run -a ctest`, as `make test` does) on the xcb platform: VTK 9.1
# needs GLX (DESIGN.md section 4).
find_package(Qt6 6.4 REQUIRED COMPONENTS Test)

add_executable(test_ui_viewport test_viewport.cpp)
set_target_properties(test_ui_viewport PROPERTIES AUTOMOC ON)
target_link_libraries(test_ui_viewport PRIVATE lithoscan_ui_viewport Qt6::Test)
# The streamed-cloud test leaves its frame here, to be looked at.
target_compile_definitions(test_ui_viewport PRIVATE
  LITHOSCAN_VIEWPORT_SCREENSHOT="${CMAKE_BINARY_DIR}/viewport-test.png")
lithoscan_warnings(test_ui_viewport)
add_test(NAME ui_viewport COMMAND test_ui_viewport)
set_tests_properties(ui_viewport PROPERTIES LABELS ui TIMEOUT 300 ENVIRONMENT "QT_QPA_PLATFORM=xcb")

# The end-to-end GUI session (issue 15): the main window on the demo gantry through every page.
# It runs lithoscan-gantry-sim from build/bin (LITHOSCAN_GANTRY_SIM) and keeps its screenshots
# in build/gui-screens for docs/user-guide.md.
add_executable(test_ui_gui_session test_gui_session.cpp)
set_target_properties(test_ui_gui_session PROPERTIES AUTOMOC ON)
target_link_libraries(test_ui_gui_session PRIVATE lithoscan_ui_main lithoscan_io Qt6::Test)
target_compile_definitions(test_ui_gui_session PRIVATE LITHOSCAN_GUI_SCREENSHOTS="${CMAKE_BINARY_DIR}/gui-screens")
add_dependencies(test_ui_gui_session lithoscan-gantry-sim)
lithoscan_warnings(test_ui_gui_session)
add_test(NAME ui_gui_session COMMAND test_ui_gui_session)
set_tests_properties(ui_gui_session PROPERTIES LABELS "ui;e2e" TIMEOUT 900 ENVIRONMENT
  "QT_QPA_PLATFORM=xcb;QTEST_FUNCTION_TIMEOUT=840000;LITHOSCAN_GANTRY_SIM=$<TARGET_FILE:lithoscan-gantry-sim>")
