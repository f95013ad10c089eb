# Tests of core/synthetic: one executable per source file.
foreach(name random tool_types outline polyline_distance heightfield_tool stone_tool tool_designs scan_sampler
             stable_pose footprint board_scene scene_json)
  lithoscan_unit_test(test_synthetic_${name} SOURCES test_${name}.cpp LIBS lithoscan_synthetic TBB::tbb)
endforeach()
