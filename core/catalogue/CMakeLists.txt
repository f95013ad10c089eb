include(${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists_export.cmake)

# The artifact catalogue on Qt SQL (SQLite by default, PostgreSQL for a lab): the only part of
# core that uses Qt (Core and Sql, no widgets).
add_library(lithoscan_catalogue
  records.cpp
  database.cpp
  wal_checkpointer.cpp
  pg_binary.cpp
  schema.cpp
  blob_codec.cpp
  catalogue.cpp
  catalogue_meshes.cpp
  catalogue_annotations.cpp
  catalogue_check.cpp
  csv.cpp
  catalogue_import.cpp
  catalogue_export.cpp)
# libpq itself (Debian libpq-dev) for the blobs in binary (pg_binary.h), on the connection QPSQL opens.
find_package(PostgreSQL REQUIRED)
target_link_libraries(lithoscan_catalogue PUBLIC lithoscan_catalogue_export lithoscan_io Qt6::Core Qt6::Sql
  PRIVATE lithoscan_reconstruction lithoscan_repair PostgreSQL::PostgreSQL)
target_compile_definitions(lithoscan_catalogue PRIVATE LITHOSCAN_VERSION="${PROJECT_VERSION}")
lithoscan_warnings(lithoscan_catalogue)
