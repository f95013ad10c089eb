# lithoscan_ui_viewport: the 3D viewport of the desktop application, our own widget that hosts a
# vtkGenericOpenGLRenderWindow in a native GL window (DESIGN.md section 4; viewport_surface.h).
# VTK's Qt module (GUISupportQt) is built for Qt 5 in Debian 12 and must never be linked: Qt 5
# and Qt 6 cannot share a process.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel RenderingCore RenderingOpenGL2
             InteractionStyle RenderingFreeType RenderingAnnotation)

add_library(lithoscan_ui_viewport
  vtk_viewport.cpp
  viewport_surface.cpp
  viewport_events.cpp
  interaction_styles.cpp
  point_stream.cpp
  point_feeder.cpp
  mesh_actor.cpp
  board_overlay.cpp)
set_target_properties(lithoscan_ui_viewport PROPERTIES AUTOMOC ON)
target_include_directories(lithoscan_ui_viewport PUBLIC ${CMAKE_SOURCE_DIR}/ui)
# xcb: the viewport's native window passes keys to the main window (viewport_surface.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(XCB REQUIRED IMPORTED_TARGET xcb)
target_link_libraries(lithoscan_ui_viewport
  PUBLIC Qt6::Core Qt6::Gui Qt6::Widgets lithoscan_geometry
  PRIVATE Qt6::OpenGL PkgConfig::XCB ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS lithoscan_ui_viewport MODULES ${VTK_LIBRARIES})
lithoscan_warnings(lithoscan_ui_viewport)
