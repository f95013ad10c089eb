add_subdirectory(cli)
add_subdirectory(gantry-sim)
