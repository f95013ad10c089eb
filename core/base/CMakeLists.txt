# Errors, progress, the allocator policy and child processes, shared by every stage of core.
add_library(lithoscan_base error.cpp allocator.cpp child_process.cpp)
target_include_directories(lithoscan_base PUBLIC ${CMAKE_SOURCE_DIR}/core)
lithoscan_warnings(lithoscan_base)
