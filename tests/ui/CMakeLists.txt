# Qt Test programs of ui/, label "ui". They open real windows and render with OpenGL, so they
# run under Xvfb (`xvfb-run -a ctest`, as `make test` does) on the xcb platform: VTK 9.1
# needs GLX (DESIGN.md section 4).
find_package(Qt6 6.4 REQUIRED COMPONENTS Test)

add_executable(test_ui_viewport test_viewport.cpp)
set_target_properties(test_ui_viewport PROPERTIES AUTOMOC ON)
find_package(VTK REQUIRED COMPONENTS RenderingCore)  # the overlay test looks at the renderer's props
find_package(PkgConfig REQUIRED)
pkg_check_modules(XCB REQUIRED IMPORTED_TARGET xcb)  # the keyboard test reads the GL window's event mask
target_link_libraries(test_ui_viewport PRIVATE lithoscan_ui_viewport Qt6::Test VTK::RenderingCore PkgConfig::XCB)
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

# The controllers (issue 15: "Qt Test covers the controllers and models"), one program each,
# without widgets: they run offscreen. lithoscan_ui_controller_test(NAME SOURCE LIBS ... [SIM]):
# SIM ones start lithoscan-gantry-sim and find it through LITHOSCAN_GANTRY_SIM.
function(lithoscan_ui_controller_test name source)
  cmake_parse_arguments(T "SIM" "TIMEOUT" "LIBS" ${ARGN})
  add_executable(${name} ${source})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE lithoscan_ui_controllers Qt6::Test ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  lithoscan_warnings(${name})
  string(REPLACE "test_ui_" "ui_" test ${name})
  add_test(NAME ${test} COMMAND ${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  math(EXPR function_ms "${T_TIMEOUT} * 1000 - 30000")
  set(env "QT_QPA_PLATFORM=offscreen;QTEST_FUNCTION_TIMEOUT=${function_ms}")
  if(T_SIM)
    add_dependencies(${name} lithoscan-gantry-sim)
    list(APPEND env "LITHOSCAN_GANTRY_SIM=$<TARGET_FILE:lithoscan-gantry-sim>")
  endif()
  set_tests_properties(${test} PROPERTIES LABELS ui TIMEOUT ${T_TIMEOUT} ENVIRONMENT "${env}")
endfunction()

lithoscan_ui_controller_test(test_ui_annotation_document test_annotation_document.cpp)
lithoscan_ui_controller_test(test_ui_grouping_model test_grouping_model.cpp LIBS lithoscan_synthetic TBB::tbb)
lithoscan_ui_controller_test(test_ui_processing_queue test_processing_queue.cpp LIBS lithoscan_synthetic TBB::tbb TIMEOUT 900)
lithoscan_ui_controller_test(test_ui_catalogue_model test_catalogue_model.cpp LIBS lithoscan_synthetic)
lithoscan_ui_controller_test(test_ui_scan_controller test_scan_controller.cpp LIBS lithoscan_synthetic SIM TIMEOUT 900)
