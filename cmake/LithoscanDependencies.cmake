# Finds the libraries of DESIGN.md section 4. scripts/install-deps.sh installs them on Debian 12;
# a missing one fails here with the Debian package to install.
macro(lithoscan_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "Lithoscan needs ${pkg}: run scripts/install-deps.sh (Debian package ${debian})")
  endif()
endmacro()

lithoscan_require(Eigen3 libeigen3-dev NO_MODULE)
lithoscan_require(TBB libtbb-dev)
lithoscan_require(OpenMesh libopenmesh-dev)
lithoscan_require(nlohmann_json nlohmann-json3-dev)
lithoscan_require(Qhull libqhull-dev)
lithoscan_require(CLI11 libcli11-dev)
find_package(Threads REQUIRED)

# nanoflann ships only a header (Debian's package has no CMake config).
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp)
if(NOT NANOFLANN_INCLUDE_DIR)
  message(FATAL_ERROR "Lithoscan needs nanoflann: run scripts/install-deps.sh (Debian package libnanoflann-dev)")
endif()
add_library(lithoscan_nanoflann INTERFACE)
target_include_directories(lithoscan_nanoflann SYSTEM INTERFACE ${NANOFLANN_INCLUDE_DIR})

if(LITHOSCAN_BUILD_TESTS)
  lithoscan_require(GTest libgtest-dev)
endif()
if(LITHOSCAN_BUILD_BENCH)
  lithoscan_require(benchmark libbenchmark-dev)
endif()

# libserialport (real serial ports; ptys go through POSIX termios, DESIGN.md section 4).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSERIALPORT IMPORTED_TARGET libserialport)
if(NOT LIBSERIALPORT_FOUND)
  message(FATAL_ERROR "Lithoscan needs libserialport: run scripts/install-deps.sh (Debian package libserialport-dev)")
endif()

# Qt Core and Qt SQL for core/catalogue (the only part of core that uses Qt: DESIGN.md section 2).
lithoscan_require(Qt6 qt6-base-dev 6.4 COMPONENTS Core Sql)
