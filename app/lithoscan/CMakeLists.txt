# lithoscan: the desktop application.
find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets)
add_executable(lithoscan main.cpp)
target_link_libraries(lithoscan PRIVATE lithoscan_ui_main)
target_compile_definitions(lithoscan PRIVATE LITHOSCAN_VERSION="${PROJECT_VERSION}")
lithoscan_warnings(lithoscan)
