# Tests of the catalogue's labelled-mesh exporters. Every exported file is read back by assimp
# (libassimp-dev), a reader independent of ours, linked into this test only.
find_package(assimp REQUIRED CONFIG)
lithoscan_unit_test(test_mesh_export SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_mesh_export.cpp
                    LIBS lithoscan_catalogue_export lithoscan_synthetic assimp::assimp nlohmann_json::nlohmann_json)
