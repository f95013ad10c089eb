lithoscan_unit_test(test_repair SOURCES test_vertex_coupling.cpp test_self_intersection.cpp test_patch_obstacles.cpp test_patch_insertion.cpp
                    LIBS lithoscan_repair)
lithoscan_unit_test(test_repair_tools SOURCES test_fill_holes.cpp LIBS lithoscan_repair lithoscan_synthetic lithoscan_reconstruction)
lithoscan_unit_test(test_repair_punched SOURCES test_punched_holes.cpp LIBS lithoscan_repair lithoscan_synthetic)
