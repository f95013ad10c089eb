lithoscan_unit_test(test_processing
  SOURCES test_board_points.cpp test_merging.cpp test_registration.cpp test_grouping.cpp test_calibration.cpp test_pipeline.cpp test_group_edits.cpp
  LIBS lithoscan_processing lithoscan_synthetic TBB::tbb)
