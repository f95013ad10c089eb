# Point clouds, the kNN index (nanoflann behind a small interface) and normal estimation.
add_library(lithoscan_geometry point_cloud.cpp head.cpp knn_index.cpp grid_neighbors.cpp normals.cpp spatial_order.cpp
            radix_sort.cpp)
target_link_libraries(lithoscan_geometry PUBLIC lithoscan_base Eigen3::Eigen
                      PRIVATE lithoscan_nanoflann TBB::tbb)
lithoscan_warnings(lithoscan_geometry)
