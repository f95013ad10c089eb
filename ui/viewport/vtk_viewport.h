// VtkViewport: the desktop application's 3D view, a widget that hosts a
// vtkGenericOpenGLRenderWindow with one vtkRenderer in a native OpenGL window of its own
// (viewport_surface.h says why not a QOpenGLWidget: it made every repaint of the main window
// a composed GL frame).
//
// VTK's own Qt widget (GUISupportQt) is built for Qt 5 in Debian 12 and Qt 5 and Qt 6 cannot
// share a process, so this widget follows the recipe of DESIGN.md section 4, verified under
// Xvfb with Mesa llvmpipe: call setDefaultSurfaceFormat() before the QApplication exists
// (OpenGL 3.2 core, depth 24, no multisampling); VTK's make-current requests are answered
// with QOpenGLContext::makeCurrent on the viewport's window, whose context this class owns;
// each paint renders VTK's own framebuffer and blits it into the window's.
//
// Mouse, wheel and key events go to a vtkGenericRenderWindowInteractor with a trackball style,
// or a top-down style (2D pan and zoom, the camera looking down -z) for the board. Renders are
// requested with render(), never done outside paintGL; render() coalesces requests into at
// most one frame per frame interval (twice the last paint's time, 16-250 ms), because a paint
// runs on the UI thread and a stream of blocks would otherwise keep it painting.
//
// Data goes in as PointStreamActor (a growing cloud) and MeshActor (a labelled mesh); the
// header keeps VTK out (pimpl, forward declarations) so the rest of ui/ includes it cheaply.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include <QColor>
#include <QImage>
#include <QPoint>
#include <QWidget>

class QOpenGLContext;

class vtkProp;
class vtkRenderer;
class vtkGenericOpenGLRenderWindow;

namespace lithoscan::ui {

class PointStreamActor;
class MeshActor;

enum class InteractionMode { Trackball, TopDown };

// Where the camera looks from, in the board's (or an artifact's) frame, z up: Front looks
// along +y, Back along -y, Left along +x, Right along -x (all with z up), Top along -z and
// Bottom along +z (both with y up).
enum class StandardView { Front, Back, Left, Right, Top, Bottom };

// A pick: the id of the point or face (cell) under the cursor and where the ray met it.
struct PickHit {
    std::int64_t id = -1;
    std::array<double, 3> position{};
};

class ViewportSurface;

class VtkViewport : public QWidget {
    Q_OBJECT

public:
    explicit VtkViewport(QWidget* parent = nullptr);
    ~VtkViewport() override;

    // Sets QSurfaceFormat's default to what VTK 9.1 needs; call in main() before QApplication.
    static void setDefaultSurfaceFormat();

    // Shows a cloud or a mesh. The viewport keeps a reference to the actor's VTK objects, so
    // the C++ object may die first; remove() takes it out of the view. pickPoint considers the
    // clouds added here, pickFace the meshes.
    void add(PointStreamActor& cloud);
    void add(MeshActor& mesh);
    void remove(PointStreamActor& cloud);
    void remove(MeshActor& mesh);

    void setBackground(const QColor& colour);

    // At most this many points of all the clouds are drawn per frame (0: no bound): past it each
    // chunk of each cloud draws the same fraction of its drawn set, a uniform sample (see
    // PointStreamActor). A paint runs on the UI thread, so what it draws bounds the UI's stalls.
    // By default the budget adapts to the machine: before each frame it is scaled by the last
    // frame's time against kTargetFrameMs (at most halved or doubled a frame), starting from
    // 50k, so that a frame that also uploads a scan's new points stays short on Mesa llvmpipe
    // and a GPU soon draws every point. setPointBudget fixes it instead;
    // setAdaptivePointBudget(true) lets it adapt again from there.
    static constexpr std::size_t kDefaultPointBudget = 50'000;
    static constexpr double kTargetFrameMs = 20.0;
    void setPointBudget(std::size_t points);
    void setAdaptivePointBudget(bool adaptive);
    bool adaptivePointBudget() const noexcept;
    std::size_t pointBudget() const noexcept;  // the budget of the last frame drawn
    std::size_t pointsDrawnLastFrame() const noexcept;
    double lastFrameMs() const noexcept;  // what the last frame took VTK to draw and blit

    void setInteractionMode(InteractionMode mode);  // TopDown also turns the camera to Top
    InteractionMode interactionMode() const noexcept;

    void setOrthographic(bool orthographic);
    bool isOrthographic() const;

    // Turns the camera to a standard view and fits everything visible into it.
    void setStandardView(StandardView view);
    // Fits everything visible (or the box xmin, xmax, ymin, ymax, zmin, zmax) into the view,
    // keeping the direction of view.
    void resetCamera();
    void resetCamera(const std::array<double, 6>& bounds);

    // Unit direction of projection (from the camera to its focal point) and the view-up vector.
    std::array<double, 3> cameraDirection() const;
    std::array<double, 3> cameraViewUp() const;
    std::array<double, 3> cameraFocalPoint() const;

    // The point of an added cloud, or the face of an added mesh, under a widget pixel (logical
    // coordinates, origin top left); nothing over the background.
    std::optional<PickHit> pickPoint(QPoint pixel) const;
    std::optional<PickHit> pickFace(QPoint pixel) const;

    // Where the ray through a widget pixel meets the plane z = `z` (the glass board is z = 0),
    // for the lasso on the board; nothing when the ray runs parallel to it.
    std::optional<std::array<double, 3>> groundPoint(QPoint pixel, double z = 0) const;
    // A world point's widget pixel (logical coordinates, origin top left) and its depth (0..1),
    // for the annotation lasso.
    std::array<double, 3> worldToWidget(const std::array<double, 3>& world) const;

    // Adds or removes any VTK prop (an overlay of outlines and numbers, a scale bar).
    void addProp(vtkProp* prop);
    void removeProp(vtkProp* prop);

    // Makes the OpenGL context and VTK's resources now, with a first frame into VTK's
    // framebuffer, rather than at the first show (100-250 ms on a software renderer).
    void prepare();

    // Renders now and returns the frame (read back from VTK's framebuffer); a null image when
    // no OpenGL context can be made. Hides QWidget::grab, which cannot see the native window.
    QImage grab();

    // Schedules a repaint (new data, a camera change made through renderer()); calls within a
    // frame interval make one frame.
    void render();

    // For what this class does not wrap (e.g. a scale bar). Null never.
    vtkRenderer* renderer() const noexcept;
    vtkGenericOpenGLRenderWindow* renderWindow() const noexcept;

    struct Impl;  // opaque: the VTK objects (viewport_impl.h)

signals:
    void frameRendered();

protected:
    bool event(QEvent* event) override;  // a cursor set on the widget goes to its window

    void mousePressEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void keyReleaseEvent(QKeyEvent* event) override;
    void enterEvent(QEnterEvent* event) override;
    void leaveEvent(QEvent* event) override;

private:
    friend class ViewportSurface;
    // The window's context, made (and VTK initialised in it) on first use; null when OpenGL
    // fails. A frame: VTK renders and its picture goes into `framebuffer` of the window.
    QOpenGLContext* ensureContext();
    void paintFrame(unsigned framebuffer);
    void syncSize();  // VTK's size from the window's, in device pixels
    void scheduleFrame();

    std::unique_ptr<Impl> d_;
    ViewportSurface* surface_;  // owned by its container widget
};

// A picture of a top-level widget as the user sees it: QWidget::grab() with the frame of
// every visible VtkViewport in it painted where it is (grab() alone leaves their areas empty).
QImage grabWithViewports(QWidget* window);

}  // namespace lithoscan::ui
