# lithoscan-cli: one file per subcommand.
add_executable(lithoscan-cli main.cpp cmd_convert.cpp cmd_stats.cpp cmd_synth.cpp cmd_synth_board.cpp cmd_demo.cpp cmd_reconstruct.cpp cmd_fill_holes.cpp cmd_ports.cpp cmd_scan.cpp cmd_calibrate.cpp cmd_process.cpp cmd_catalogue.cpp)
target_include_directories(lithoscan-cli PRIVATE ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(lithoscan-cli PRIVATE lithoscan_io lithoscan_synthetic lithoscan_reconstruction lithoscan_repair lithoscan_acquisition lithoscan_processing lithoscan_catalogue lithoscan_pipeline TBB::tbb CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(lithoscan-cli PRIVATE LITHOSCAN_VERSION="${PROJECT_VERSION}")
lithoscan_warnings(lithoscan-cli)
