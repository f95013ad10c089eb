# The gantry (DESIGN.md section 5): transports, the GRBL 1.1 motion client, the sensor-hub
# protocol (docs/protocol.md) and its client, and the scan session with its journal.
add_library(lithoscan_acquisition
  cobs.cpp
  crc32.cpp
  hub_protocol.cpp
  posix_transport.cpp
  serialport_transport.cpp
  pty.cpp
  grbl_codes.cpp
  grbl_client.cpp
  head_model.cpp
  sensor_client.cpp
  journal.cpp
  scan_plan.cpp
  scan_session.cpp
  work_frame.cpp
)
target_include_directories(lithoscan_acquisition PUBLIC ${CMAKE_SOURCE_DIR}/core)
target_link_libraries(lithoscan_acquisition
  PUBLIC lithoscan_geometry Threads::Threads
  PRIVATE PkgConfig::LIBSERIALPORT nlohmann_json::nlohmann_json)
lithoscan_warnings(lithoscan_acquisition)
