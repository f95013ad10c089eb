# Qt 6 widgets of the desktop application (DESIGN.md section 2): one folder per part, one
# target per folder. The viewport comes first; pages and controllers build on it.
add_subdirectory(viewport)
