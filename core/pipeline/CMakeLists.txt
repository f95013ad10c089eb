# The jobs that the CLI, the desktop application and the tests all start (DESIGN.md section 2):
# a whole scan session through the board pipeline into files and a catalogue.
add_library(lithoscan_pipeline session_job.cpp artifact_output.cpp)
target_link_libraries(lithoscan_pipeline
  PUBLIC lithoscan_processing lithoscan_catalogue nlohmann_json::nlohmann_json
  PRIVATE lithoscan_io)
lithoscan_warnings(lithoscan_pipeline)
