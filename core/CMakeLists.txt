# One folder per stage, one library target per folder; later stages link earlier ones only.
add_subdirectory(base)
add_subdirectory(geometry)
add_subdirectory(mesh)
add_subdirectory(io)
add_subdirectory(synthetic)
add_subdirectory(acquisition)
add_subdirectory(reconstruction)
add_subdirectory(repair)
