lithoscan_unit_test(test_base SOURCES test_error.cpp test_progress.cpp LIBS lithoscan_base)
