// The native OpenGL window a VtkViewport draws in, embedded with QWidget::createWindowContainer
// (internal to ui/viewport).
//
// Why not a QOpenGLWidget: once a QOpenGLWidget is anywhere in a top-level window, Qt composes
// that whole window through OpenGL on every repaint of any widget in it (its backing store is
// uploaded as a texture and drawn with every GL widget's texture, then swapped), even while the
// GL widget is hidden. On Mesa llvmpipe under Xvfb a 1400 x 860 window then took 17-33 ms to
// repaint a label or a table row, against 0.5 ms without it, and 35-120 ms while workers ran:
// the main window's every progress update was a UI stall (issue 15: at most 50 ms). A native
// child window keeps the rest of the window painted by the raster engine, and the viewport's
// frames cost only what VTK draws (measured: 0.6 ms for the table's repaint, 2 ms for a GL
// frame that only clears).
//
// The window hands its mouse and wheel events to the widget, where VtkViewport's handlers and
// the pages' event filters see them as before. The keyboard stays with the main window, so that
// its shortcuts work with the pointer over a viewport (tried with xdotool under Xvfb): the window
// takes no focus, a click on it activates the main window and focuses the VtkViewport widget,
// and on X11 it does not select key events, so X passes them to the main window.
#pragma once

#include <QWindow>

namespace lithoscan::ui {

class VtkViewport;

class ViewportSurface : public QWindow {
public:
    explicit ViewportSurface(VtkViewport& owner);

    // Draws a frame now if the window is on screen (VtkViewport::paintFrame) and shows it.
    void paint();

protected:
    bool event(QEvent* event) override;
    void exposeEvent(QExposeEvent* event) override;

private:
    VtkViewport& owner_;
};

}  // namespace lithoscan::ui
