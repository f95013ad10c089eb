lithoscan_unit_test(test_base SOURCES test_error.cpp test_progress.cpp test_thread_priority.cpp LIBS lithoscan_base TBB::tbb)
