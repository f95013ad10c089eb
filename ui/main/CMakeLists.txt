# lithoscan_ui_main: the main window that holds the pages and leads from one step to the next.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets)
add_library(lithoscan_ui_main main_window.cpp)
set_target_properties(lithoscan_ui_main PROPERTIES AUTOMOC ON)
target_include_directories(lithoscan_ui_main PUBLIC ${CMAKE_SOURCE_DIR}/ui)
target_link_libraries(lithoscan_ui_main PUBLIC Qt6::Widgets lithoscan_ui_pages)
lithoscan_warnings(lithoscan_ui_main)
