# lithoscan-gantry-sim: the gantry on two pseudo-terminals. The pieces are a library so that the
# unit tests can drive the motion controller, the hub and the optics without ptys.
add_library(lithoscan_gantry_sim STATIC sim_motion.cpp sim_hub.cpp sim_optics.cpp sim_scene.cpp)
target_include_directories(lithoscan_gantry_sim PUBLIC ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(lithoscan_gantry_sim PUBLIC lithoscan_acquisition lithoscan_synthetic PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
lithoscan_warnings(lithoscan_gantry_sim)

add_executable(lithoscan-gantry-sim main.cpp)
target_link_libraries(lithoscan-gantry-sim PRIVATE lithoscan_gantry_sim lithoscan_synthetic CLI11::CLI11)
lithoscan_warnings(lithoscan-gantry-sim)
