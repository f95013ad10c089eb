# Lithoscan: options, dependencies, subdirectories. Nothing else lives here.
cmake_minimum_required(VERSION 3.25)
# C is enabled because VTK's imported targets probe MPI::MPI_C (DESIGN.md section 4).
project(lithoscan VERSION 0.1.0 LANGUAGES C CXX)

option(LITHOSCAN_BUILD_UI "Build the Qt desktop application" ON)
option(LITHOSCAN_BUILD_TESTS "Build the tests" ON)
option(LITHOSCAN_BUILD_BENCH "Build the benchmarks in tests/bench" ON)
option(LITHOSCAN_BENCH_PCL "Benchmark against PCL (benchmark-only dependency)" OFF)
option(LITHOSCAN_BENCH_CGAL "Benchmark against CGAL (benchmark-only dependency)" OFF)
option(LITHOSCAN_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(LithoscanWarnings)
include(LithoscanSanitizers)
include(LithoscanDependencies)

if(LITHOSCAN_BUILD_TESTS OR LITHOSCAN_BUILD_BENCH)
  enable_testing()
endif()

add_subdirectory(core)
if(LITHOSCAN_BUILD_UI)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
if(LITHOSCAN_BUILD_TESTS OR LITHOSCAN_BUILD_BENCH)
  add_subdirectory(tests)
endif()
