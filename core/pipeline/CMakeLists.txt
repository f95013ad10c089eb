# The jobs that the CLI, the desktop application and the tests all start (DESIGN.md section 2):
# a whole scan session through the board pipeline into files and a catalogue, the head
# calibration, the demo gantry (the simulator as a child process), and unlock and home after a
# GRBL alarm (motion_actions.h).
add_library(lithoscan_pipeline session_job.cpp artifact_output.cpp calibration_job.cpp simulated_gantry.cpp motion_actions.cpp)
target_link_libraries(lithoscan_pipeline
  PUBLIC lithoscan_processing lithoscan_catalogue lithoscan_acquisition lithoscan_synthetic nlohmann_json::nlohmann_json
  PRIVATE lithoscan_io)
lithoscan_warnings(lithoscan_pipeline)
