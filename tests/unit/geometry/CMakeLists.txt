lithoscan_unit_test(test_geometry
  SOURCES test_point_cloud.cpp test_head.cpp test_knn_index.cpp test_grid_neighbors.cpp test_normals.cpp test_spatial_order.cpp
  LIBS lithoscan_geometry)
