lithoscan_unit_test(test_mesh SOURCES test_tri_mesh.cpp test_mesh_stats.cpp test_orientation.cpp test_loop_triangulation.cpp
                    LIBS lithoscan_mesh)
