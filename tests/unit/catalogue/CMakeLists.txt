include(${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists_export.cmake)
# The catalogue itself on both engines; PostgreSQL from the ctest fixture (tests/support).
lithoscan_unit_test(test_catalogue SOURCES test_catalogue.cpp LIBS lithoscan_catalogue lithoscan_synthetic Qt6::Sql)
lithoscan_requires_postgres(test_catalogue)
include(${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists_processes.cmake)
