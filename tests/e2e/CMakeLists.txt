# End-to-end tests: whole commands run as a user runs them, lithoscan-cli and, where the
# gantry is involved, lithoscan-gantry-sim on pseudo-terminals.
# lithoscan_e2e_test(NAME SOURCES a.cpp LIBS lib1 lib2): one GoogleTest executable with the
# label "e2e" that knows where both programs are and is built after them.
function(lithoscan_e2e_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} lithoscan_base nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE LITHOSCAN_CLI="$<TARGET_FILE:lithoscan-cli>"
                             LITHOSCAN_GANTRY_SIM="$<TARGET_FILE:lithoscan-gantry-sim>")
  add_dependencies(${name} lithoscan-cli lithoscan-gantry-sim)
  lithoscan_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS e2e DISCOVERY_TIMEOUT 60)
endfunction()

lithoscan_e2e_test(test_e2e_cli SOURCES test_cli.cpp test_cli_fill_holes.cpp LIBS lithoscan_io lithoscan_mesh)
# The gantry (issue 5): lithoscan-gantry-sim on pseudo-terminals, lithoscan-cli scan against it.
lithoscan_e2e_test(test_e2e_gantry SOURCES test_gantry.cpp test_gantry_grbl.cpp LIBS lithoscan_acquisition lithoscan_synthetic lithoscan_io)
# From board to artifacts (issue 6): calibrate and process against the simulator.
lithoscan_e2e_test(test_e2e_processing SOURCES test_processing.cpp LIBS lithoscan_acquisition lithoscan_synthetic lithoscan_io lithoscan_geometry)
# The catalogue from the command line (issue 14), on SQLite and on the tests' PostgreSQL server.
lithoscan_e2e_test(test_e2e_catalogue SOURCES test_catalogue_cli.cpp LIBS lithoscan_io lithoscan_synthetic Qt6::Sql)
lithoscan_requires_postgres(test_e2e_catalogue)
# No executable loads Qt 5 (issue 15: ldd of every executable shows no libQt5).
if(LITHOSCAN_BUILD_UI)
  add_test(NAME e2e_no_qt5 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_qt5.sh ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(e2e_no_qt5 PROPERTIES LABELS e2e)
endif()
