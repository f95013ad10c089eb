lithoscan_unit_test(test_mesh SOURCES test_tri_mesh.cpp test_mesh_stats.cpp test_orientation.cpp LIBS lithoscan_mesh)
