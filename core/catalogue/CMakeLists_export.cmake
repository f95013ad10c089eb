# The catalogue's label legend and its labelled-mesh exporters (PLY, OBJ + MTL, STL, OFF, glTF
# binary): Qt-free, so that the CLI links them without Qt. tinygltf is Debian's shared build
# (libtinygltf-dev: TinyGLTFConfig.cmake, target TinyGLTF::TinyGLTF); it stays private, since
# no public header names its types.
find_package(TinyGLTF REQUIRED CONFIG)
add_library(lithoscan_catalogue_export
  labels.cpp
  mesh_export.cpp
  export_obj.cpp
  export_off.cpp
  export_gltf.cpp)
target_link_libraries(lithoscan_catalogue_export
  PUBLIC lithoscan_io
  PRIVATE TinyGLTF::TinyGLTF)
lithoscan_warnings(lithoscan_catalogue_export)
