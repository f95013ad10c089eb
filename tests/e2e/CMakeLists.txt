# End-to-end tests: whole lithoscan-cli commands run as a user runs them.
add_executable(test_e2e_cli test_cli.cpp test_cli_fill_holes.cpp)
target_link_libraries(test_e2e_cli PRIVATE lithoscan_io lithoscan_mesh nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_include_directories(test_e2e_cli PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(test_e2e_cli PRIVATE LITHOSCAN_CLI="$<TARGET_FILE:lithoscan-cli>")
add_dependencies(test_e2e_cli lithoscan-cli lithoscan-gantry-sim)
lithoscan_warnings(test_e2e_cli)
gtest_discover_tests(test_e2e_cli PROPERTIES LABELS e2e DISCOVERY_TIMEOUT 60)

# The gantry (issue 5): lithoscan-gantry-sim on pseudo-terminals, lithoscan-cli scan against it.
add_executable(test_e2e_gantry test_gantry.cpp)
target_link_libraries(test_e2e_gantry PRIVATE lithoscan_acquisition lithoscan_synthetic lithoscan_io nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_include_directories(test_e2e_gantry PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(test_e2e_gantry PRIVATE LITHOSCAN_CLI="$<TARGET_FILE:lithoscan-cli>"
                           LITHOSCAN_GANTRY_SIM="$<TARGET_FILE:lithoscan-gantry-sim>")
add_dependencies(test_e2e_gantry lithoscan-cli lithoscan-gantry-sim)
lithoscan_warnings(test_e2e_gantry)
gtest_discover_tests(test_e2e_gantry PROPERTIES LABELS e2e DISCOVERY_TIMEOUT 60)

# From board to artifacts (issue 6): calibrate and process against the simulator.
add_executable(test_e2e_processing test_processing.cpp)
target_link_libraries(test_e2e_processing PRIVATE lithoscan_acquisition lithoscan_synthetic lithoscan_io nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_include_directories(test_e2e_processing PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(test_e2e_processing PRIVATE LITHOSCAN_CLI="$<TARGET_FILE:lithoscan-cli>"
                           LITHOSCAN_GANTRY_SIM="$<TARGET_FILE:lithoscan-gantry-sim>")
add_dependencies(test_e2e_processing lithoscan-cli lithoscan-gantry-sim)
lithoscan_warnings(test_e2e_processing)
gtest_discover_tests(test_e2e_processing PROPERTIES LABELS e2e DISCOVERY_TIMEOUT 60)
