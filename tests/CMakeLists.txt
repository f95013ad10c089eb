# Tests run through CTest with labels: unit (GoogleTest, a file per source file), e2e (whole
# commands), ui (Qt Test under Xvfb). Benchmarks live in bench/ and are not tests.

# lithoscan_unit_test(NAME SOURCES a.cpp b.cpp LIBS lib1 lib2): one GoogleTest executable,
# its tests registered one by one with the label "unit".
function(lithoscan_unit_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  lithoscan_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

if(LITHOSCAN_BUILD_TESTS)
  include(GoogleTest)
  include(${CMAKE_CURRENT_SOURCE_DIR}/support/PostgresFixture.cmake)
  add_subdirectory(unit)
  add_subdirectory(e2e)
  add_subdirectory(support)
  if(LITHOSCAN_BUILD_UI)
    add_subdirectory(ui)
  endif()
endif()
if(LITHOSCAN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
