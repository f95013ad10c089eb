# Errors, progress and the allocator policy shared by every stage of core.
add_library(lithoscan_base error.cpp allocator.cpp)
target_include_directories(lithoscan_base PUBLIC ${CMAKE_SOURCE_DIR}/core)
lithoscan_warnings(lithoscan_base)
