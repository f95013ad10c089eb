# lithoscan_ui_pages: one widget per step of the procedure (issue 15): scan session, grouping,
# processing, catalogue, inspection, annotation, and what they share (the board map, the
# artifact loader, colours). Thin: what they do is ui/controllers' and core's.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Concurrent)
find_package(VTK REQUIRED COMPONENTS RenderingCore RenderingAnnotation RenderingFreeType)

add_library(lithoscan_ui_pages
  board_map.cpp
  colours.cpp
  oblique_view.cpp
  page_layout.cpp
  artifact_view.cpp
  scan_page.cpp
  grouping_page.cpp
  processing_page.cpp
  inspection_page.cpp
  annotation_page.cpp
  catalogue_page.cpp)
set_target_properties(lithoscan_ui_pages PROPERTIES AUTOMOC ON)
target_include_directories(lithoscan_ui_pages PUBLIC ${CMAKE_SOURCE_DIR}/ui)
target_link_libraries(lithoscan_ui_pages
  PUBLIC Qt6::Widgets lithoscan_ui_controllers lithoscan_ui_viewport
  PRIVATE Qt6::Concurrent lithoscan_synthetic VTK::RenderingCore VTK::RenderingAnnotation VTK::RenderingFreeType)
lithoscan_warnings(lithoscan_ui_pages)
