# Self-test of the PostgreSQL test harness (PostgresFixture.cmake, pg_test_server.sh,
# test_databases.h): if these fail, the catalogue's PostgreSQL tests cannot be trusted.
# A second find_package(Qt6 ...) after the catalogue's is harmless (it returns the cached result).
find_package(Qt6 COMPONENTS Core Sql QUIET)
if(NOT Qt6Sql_FOUND)
  message(FATAL_ERROR "Lithoscan's tests need Qt 6 SQL: run scripts/install-deps.sh (Debian packages qt6-base-dev libqt6sql6-psql)")
endif()

lithoscan_unit_test(test_pg_harness SOURCES test_pg_harness.cpp LIBS Qt6::Core Qt6::Sql)
lithoscan_requires_postgres(test_pg_harness)
