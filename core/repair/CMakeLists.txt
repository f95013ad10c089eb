# Hole detection and filling, smoothing and fairing (seed paper V).
add_library(lithoscan_repair hole_detection.cpp vertex_coupling.cpp couple_curve.cpp hole_crease.cpp hole_band.cpp hole_patch.cpp patch_insertion.cpp patch_obstacles.cpp smoothing.cpp fill_holes.cpp
            self_intersection.cpp)
target_link_libraries(lithoscan_repair PUBLIC lithoscan_mesh lithoscan_geometry PRIVATE TBB::tbb)
lithoscan_warnings(lithoscan_repair)
