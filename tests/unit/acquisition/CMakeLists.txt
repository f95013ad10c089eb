# Tests of core/acquisition: one executable per source file.
foreach(name cobs crc32 hub_protocol transport grbl_client journal scan_plan head_model)
  lithoscan_unit_test(test_acquisition_${name} SOURCES test_${name}.cpp LIBS lithoscan_acquisition)
endforeach()
# The simulator's motion controller, hub and optics (app/gantry-sim) without ptys.
lithoscan_unit_test(test_acquisition_gantry_sim SOURCES test_gantry_sim.cpp LIBS lithoscan_gantry_sim TBB::tbb nlohmann_json::nlohmann_json)
