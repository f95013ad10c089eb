# The catalogue's safety guarantees with real processes (issue 14, "Safety"): catalogue_worker is
# a test-only program the tests start, kill and race as child processes; the tests run on SQLite
# and on the PostgreSQL test server (tests/support/PostgresFixture.cmake).
add_executable(catalogue_worker ${CMAKE_CURRENT_LIST_DIR}/catalogue_worker.cpp)
target_link_libraries(catalogue_worker PRIVATE lithoscan_catalogue)
lithoscan_warnings(catalogue_worker)

lithoscan_unit_test(test_catalogue_processes SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_catalogue_processes.cpp
                    LIBS lithoscan_catalogue Qt6::Core Qt6::Sql)
target_compile_definitions(test_catalogue_processes PRIVATE CATALOGUE_WORKER="$<TARGET_FILE:catalogue_worker>")
add_dependencies(test_catalogue_processes catalogue_worker)
lithoscan_requires_postgres(test_catalogue_processes)
