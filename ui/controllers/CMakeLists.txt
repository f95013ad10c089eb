# lithoscan_ui_controllers: the desktop application's logic without widgets (issue 15): the scan
# session, the grouping edits, the processing queue, the annotation document with its undo
# stack, the catalogue's table and thumbnails. Qt Core and Gui only, so that Qt Test drives
# them offscreen; the jobs they start are core's.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Concurrent)

add_library(lithoscan_ui_controllers
  scan_controller.cpp
  grouping_model.cpp
  processing_queue.cpp
  annotation_document.cpp
  mesh_arrays.cpp
  thumbnail.cpp
  catalogue_model.cpp)
set_target_properties(lithoscan_ui_controllers PROPERTIES AUTOMOC ON)
target_include_directories(lithoscan_ui_controllers PUBLIC ${CMAKE_SOURCE_DIR}/ui)
target_link_libraries(lithoscan_ui_controllers
  PUBLIC Qt6::Core Qt6::Gui Qt6::Concurrent lithoscan_pipeline lithoscan_catalogue
  PRIVATE lithoscan_synthetic)
lithoscan_warnings(lithoscan_ui_controllers)
