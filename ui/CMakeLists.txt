# Qt 6 widgets of the desktop application (DESIGN.md section 2): one folder per part, one
# target per folder. viewport: the VTK view; controllers: the logic the pages show (no
# widgets, tested with Qt Test); pages: one widget per step; main: the main window.
add_subdirectory(viewport)
add_subdirectory(controllers)
add_subdirectory(pages)
add_subdirectory(main)
