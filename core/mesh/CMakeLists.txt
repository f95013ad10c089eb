# Meshes: IndexedMesh (plain arrays), TriMesh (OpenMesh) and their topology figures.
add_library(lithoscan_mesh tri_mesh.cpp mesh_stats.cpp orientation.cpp surface_distance.cpp loop_triangulation.cpp)
target_link_libraries(lithoscan_mesh PUBLIC lithoscan_geometry OpenMeshCore PRIVATE TBB::tbb)
target_compile_definitions(lithoscan_mesh PUBLIC _USE_MATH_DEFINES)
lithoscan_warnings(lithoscan_mesh)
