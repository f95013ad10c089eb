# Gopi's projection-based triangulation with the paper's layer slicing (seed paper II, IV).
add_library(lithoscan_reconstruction local_delaunay.cpp vertex_fans.cpp triangle_assembly.cpp triangle_assembly_loops.cpp triangle_assembly_mending.cpp layer_slicing.cpp point_insertion.cpp reconstruct.cpp)
target_link_libraries(lithoscan_reconstruction PUBLIC lithoscan_mesh PRIVATE TBB::tbb)
lithoscan_warnings(lithoscan_reconstruction)
