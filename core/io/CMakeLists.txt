# Readers and writers of point clouds and meshes: one file per format, plus the shared pieces
# (extension dispatch, whole-file reading, atomic writing, the text scanner).
add_library(lithoscan_io
  format.cpp
  mesh_io.cpp
  file_bytes.cpp
  atomic_file.cpp
  ply_header.cpp
  ply_reader.cpp
  ply_writer.cpp
  ply_comments.cpp
  xyz_io.cpp
  off_io.cpp
  obj_io.cpp
  stl_io.cpp
  vertex_welder.cpp
  memory_hint.cpp
  pcd_io.cpp
  om_check.cpp
  om_fast.cpp
  om_io.cpp)
target_link_libraries(lithoscan_io PUBLIC lithoscan_mesh)
lithoscan_warnings(lithoscan_io)
