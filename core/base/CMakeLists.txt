# Errors, progress, the allocator policy and child processes, shared by every stage of core.
add_library(lithoscan_base error.cpp allocator.cpp child_process.cpp thread_priority.cpp)
target_include_directories(lithoscan_base PUBLIC ${CMAKE_SOURCE_DIR}/core)
target_link_libraries(lithoscan_base PRIVATE TBB::tbb)  # thread_priority.cpp's observer
lithoscan_warnings(lithoscan_base)
