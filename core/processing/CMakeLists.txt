# From board to artifacts (seed paper III): board points from the journal with the heads'
# calibration, sphere fitting and head calibration, grouping on the glass board, registration
# to each artifact's frame, the paper's merging, and the whole-board pipeline.
add_library(lithoscan_processing
  merging.cpp
  registration.cpp
  grouping.cpp
  board_points.cpp
  sphere_fit.cpp
  head_calibration.cpp
  pipeline.cpp
  group_edits.cpp
)
target_link_libraries(lithoscan_processing
  PUBLIC lithoscan_repair lithoscan_reconstruction lithoscan_acquisition lithoscan_geometry
  PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
lithoscan_warnings(lithoscan_processing)
