# benchmarks: print figures and the ratio to their anchor; never pass/fail on time
# They are plain executables, not ctest tests: run them by hand on a quiet machine.
if(TARGET benchmark::benchmark)
  add_executable(bench_ply_io bench_ply_io.cpp)
  target_link_libraries(bench_ply_io PRIVATE lithoscan_io benchmark::benchmark)
  lithoscan_warnings(bench_ply_io)
endif()

# Surface reconstruction (issues 3 and 17): Lithoscan against PCL's greedy projection, CGAL's
# advancing front and the seed paper's Table 1. A plain main(): every step is measured in a
# forked child for its own peak memory, which Google Benchmark's in-process loop cannot give.
add_executable(bench_reconstruction
  bench_reconstruction.cpp
  bench_support_child.cpp
  bench_support_table.cpp)
target_link_libraries(bench_reconstruction PRIVATE lithoscan_reconstruction lithoscan_synthetic lithoscan_mesh TBB::tbb)
lithoscan_warnings(bench_reconstruction)
if(LITHOSCAN_BENCH_PCL)
  # PCL's VTK finds Qt 5, which defines the versionless Qt::Gui; Qt 6's Widgets (bench_viewport
  # below) then refuses to load. Found first, Qt 6 owns the versionless targets.
  if(LITHOSCAN_BUILD_UI)
    find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets)
  endif()
  find_package(PCL 1.13 REQUIRED COMPONENTS common io search features surface kdtree)
  target_sources(bench_reconstruction PRIVATE bench_reconstruction_pcl_support.cpp)
  target_compile_definitions(bench_reconstruction PRIVATE LITHOSCAN_WITH_PCL)
  # PCL's imported targets (pcl_features, pcl_surface, pcl_io) carry VTK::GUISupportQt, which is
  # built for Qt 5: linking them would put libQt5 into the executable (DESIGN.md section 4).
  # The benchmark uses none of PCL's VTK parts, so it links the libraries' files, whose own
  # dependencies are resolved by the loader, and takes only the include directories.
  target_include_directories(bench_reconstruction SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(bench_reconstruction PRIVATE
    ${PCL_COMMON_LIBRARY} ${PCL_SEARCH_LIBRARY} ${PCL_KDTREE_LIBRARY} ${PCL_FEATURES_LIBRARY}
    ${PCL_SURFACE_LIBRARY})
endif()
# CGAL's advancing-front reconstruction as the second anchor (issue 17), with its Delaunay
# triangulation built in parallel when CGAL finds TBB.
if(LITHOSCAN_BENCH_CGAL)
  find_package(CGAL REQUIRED)
  include(CGAL_TBB_support)
  target_sources(bench_reconstruction PRIVATE bench_reconstruction_cgal_support.cpp)
  target_compile_definitions(bench_reconstruction PRIVATE LITHOSCAN_WITH_CGAL)
  target_link_libraries(bench_reconstruction PRIVATE CGAL::CGAL)
  if(TARGET CGAL::TBB_support)
    target_link_libraries(bench_reconstruction PRIVATE CGAL::TBB_support)
  endif()
endif()

# Hole filling (issue 4): Lithoscan against CGAL's triangulate_refine_and_fair_hole and the seed
# paper's Table 2; forked child per measurement like bench_reconstruction.
add_executable(bench_hole_filling bench_hole_filling.cpp bench_support_child.cpp bench_support_table.cpp)
target_link_libraries(bench_hole_filling PRIVATE lithoscan_repair lithoscan_synthetic lithoscan_mesh TBB::tbb)
lithoscan_warnings(bench_hole_filling)
if(LITHOSCAN_BENCH_CGAL)
  find_package(CGAL REQUIRED)
  include(CGAL_Eigen3_support)
  target_sources(bench_hole_filling PRIVATE bench_hole_filling_cgal_support.cpp)
  target_compile_definitions(bench_hole_filling PRIVATE LITHOSCAN_WITH_CGAL)
  target_link_libraries(bench_hole_filling PRIVATE CGAL::CGAL CGAL::Eigen3_support)
endif()

# Sensor-hub frame decoder (issue 5): MB/s and the ratio to 50 MB/s.
if(TARGET benchmark::benchmark)
  add_executable(bench_hub_decoder bench_hub_decoder.cpp)
  target_link_libraries(bench_hub_decoder PRIVATE lithoscan_acquisition benchmark::benchmark)
  lithoscan_warnings(bench_hub_decoder)
endif()

# Whole-board pipeline (issue 6): N artifacts at ~150k merged points; time and peak memory
# against 600 s and 4 GB.
add_executable(bench_board_pipeline bench_board_pipeline.cpp)
target_link_libraries(bench_board_pipeline PRIVATE lithoscan_processing lithoscan_synthetic lithoscan_io TBB::tbb)
lithoscan_warnings(bench_board_pipeline)

# The catalogue (issue 14): storing, loading and listing on SQLite and on a PostgreSQL server
# the benchmark starts with the tests' script.
add_executable(bench_catalogue bench_catalogue.cpp bench_support_table.cpp)
target_link_libraries(bench_catalogue PRIVATE lithoscan_catalogue lithoscan_synthetic Qt6::Sql)
target_compile_definitions(bench_catalogue PRIVATE LITHOSCAN_PG_SCRIPT="${CMAKE_SOURCE_DIR}/tests/support/pg_test_server.sh")
lithoscan_warnings(bench_catalogue)

# The viewport (issue 15, "Viewport"): the real main window on the demo gantry at full speed,
# the UI thread's longest stall while scanning and while processing, points per second into
# the viewport, frame times at 10 M points and at a 1 M triangle mesh. It needs a display: it
# runs itself again under xvfb-run when DISPLAY is unset (so `make bench` works headless).
if(LITHOSCAN_BUILD_UI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets)
  add_executable(bench_viewport bench_viewport.cpp)
  target_link_libraries(bench_viewport PRIVATE lithoscan_ui_main lithoscan_synthetic)
  add_dependencies(bench_viewport lithoscan-gantry-sim)
  lithoscan_warnings(bench_viewport)
endif()
