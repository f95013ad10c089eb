// The VTK side of VtkViewport, shared by vtk_viewport.cpp (rendering, camera, picking) and
// viewport_events.cpp (Qt input -> VTK interactor). Internal: includes VTK.
#pragma once

#include <vector>

#include <QElapsedTimer>
#include <QTimer>

#include <vtkActor.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkNew.h>
#include <vtkPointPicker.h>
#include <vtkPolyData.h>
#include <vtkProp3D.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkStaticCellLocator.h>

#include "viewport/interaction_styles.h"
#include "viewport/vtk_viewport.h"

class QOpenGLContext;
class QSurface;

namespace lithoscan::ui {

struct VtkViewport::Impl {
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkGenericRenderWindowInteractor> interactor;
    vtkNew<detail::TrackballStyle> trackball;
    vtkNew<detail::TopDownStyle> topDown;
    vtkNew<vtkPointPicker> pointPicker;
    std::vector<vtkSmartPointer<vtkProp3D>> clouds;  // PointStreamActor::prop(): assemblies of chunks
    // A mesh with the search tree pickFace casts its rays into. The tree is built on the first
    // pick after the mesh's positions or triangles change. It searches its own vtkPolyData that
    // shares the mesh's points and triangles but not its colours: VTK 9.1's locator rebuilds
    // itself whenever its data set is modified, and recolouring (annotation) modifies the mesh.
    struct Mesh {
        vtkSmartPointer<vtkActor> actor;
        vtkSmartPointer<vtkPolyData> faces;
        vtkSmartPointer<vtkStaticCellLocator> locator;
        vtkMTimeType builtAt = 0;
    };
    std::vector<Mesh> meshes;
    InteractionMode mode = InteractionMode::Trackball;
    QOpenGLContext* context = nullptr;  // the viewport's own (ensureContext), owned by it
    QSurface* surface = nullptr;        // its native window (viewport_surface.h)

    // Device pixels of the widget (VTK works in them, Qt's events in logical pixels).
    double dpr = 1.0;

    // Coalesced renders (VtkViewport::render): a frame starts at most once per frame interval,
    // which is twice the last paint's duration (at least 16 ms, at most 250 ms), so that
    // painting never takes more than about half of the UI thread whatever a frame costs.
    std::size_t pointBudget = VtkViewport::kDefaultPointBudget;
    bool adaptiveBudget = true;
    QTimer renderTimer;          // single shot: the deferred frame request
    QElapsedTimer sinceFrame;    // since the last paint started
    double lastPaintMs = 0;
    std::size_t pointsDrawn = 0;  // in the last frame
};

}  // namespace lithoscan::ui
