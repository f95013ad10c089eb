# Procedural stone tools with ground truth (scars, edge angles), scan sampling and board scenes.
add_library(lithoscan_synthetic
  tool_types.cpp
  outline.cpp
  polyline_distance.cpp
  heightfield_tool.cpp
  tool_designs.cpp
  stone_tool.cpp
  scan_sampler.cpp
  stable_pose.cpp
  footprint.cpp
  board_scene.cpp
  scene_json.cpp
  head_sampler.cpp
  surface_samples.cpp
  punched_holes.cpp
)
target_link_libraries(lithoscan_synthetic
  PUBLIC lithoscan_mesh
  PRIVATE Qhull::qhull_r TBB::tbb nlohmann_json::nlohmann_json)
lithoscan_warnings(lithoscan_synthetic)
