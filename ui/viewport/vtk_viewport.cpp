// VtkViewport: Qt 6 hosting of a vtkGenericOpenGLRenderWindow, after the recipe of DESIGN.md
// section 4 (see vtk_viewport.h), plus the camera, the data and picking.
#include "viewport/vtk_viewport.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <cstring>

#include <QOpenGLContext>
#include <QPainter>
#include <QSurfaceFormat>
#include <QVBoxLayout>

#include <vtkAssembly.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataSet.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkOpenGLState.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProp.h>
#include <vtkProp3DCollection.h>
#include <vtkTypeInt32Array.h>
#include <vtkUnsignedCharArray.h>

#include "viewport/mesh_actor.h"
#include "viewport/point_stream.h"
#include "viewport/viewport_impl.h"
#include "viewport/viewport_surface.h"

namespace lithoscan::ui {
namespace {

// VTK asks, through events on the render window, for the context to be made current and
// whether it is. Answer with the viewport's QOpenGLContext on its window (DESIGN.md section 4).
void onMakeCurrent(vtkObject*, unsigned long, void* clientData, void*) {
    auto* d = static_cast<VtkViewport::Impl*>(clientData);
    if (d->context == nullptr || d->surface == nullptr) return;
    if (QOpenGLContext::currentContext() != d->context) d->context->makeCurrent(d->surface);
}

void onIsCurrent(vtkObject*, unsigned long, void* clientData, void* callData) {
    auto* d = static_cast<VtkViewport::Impl*>(clientData);
    *static_cast<bool*>(callData) = d->context != nullptr && QOpenGLContext::currentContext() == d->context;
}

// The interactor renders through this (its own rendering is off): a repaint request.
void onInteractorRender(vtkObject*, unsigned long, void* clientData, void*) { static_cast<VtkViewport*>(clientData)->render(); }

vtkSmartPointer<vtkCallbackCommand> callback(void (*f)(vtkObject*, unsigned long, void*, void*), void* clientData) {
    auto command = vtkSmartPointer<vtkCallbackCommand>::New();
    command->SetCallback(f);
    command->SetClientData(clientData);
    return command;
}

// The mesh behind an actor.
vtkPolyData* meshOf(vtkActor* actor) { return vtkPolyData::SafeDownCast(actor->GetMapper()->GetInput()); }

// When the positions or triangles of a mesh last changed: what its search tree depends on.
vtkMTimeType geometryTime(vtkPolyData* poly) {
    vtkMTimeType t = 0;
    if (poly->GetPoints() != nullptr) t = std::max(t, poly->GetPoints()->GetMTime());
    if (poly->GetPolys() != nullptr) t = std::max(t, poly->GetPolys()->GetMTime());
    return t;
}

// The world points where the ray through a display pixel (device pixels, y up) meets the near
// and far clipping planes.
std::pair<std::array<double, 3>, std::array<double, 3>> pickRay(vtkRenderer* renderer, double x, double y) {
    std::array<double, 3> ends[2];
    for (int k = 0; k < 2; ++k) {
        renderer->SetDisplayPoint(x, y, k);
        renderer->DisplayToWorld();
        double w[4];
        renderer->GetWorldPoint(w);
        for (int c = 0; c < 3; ++c) ends[k][static_cast<std::size_t>(c)] = w[c] / w[3];
    }
    return {ends[0], ends[1]};
}

// The chunks (actors) of the visible clouds.
template <class F>
void forEachChunk(const std::vector<vtkSmartPointer<vtkProp3D>>& clouds, F&& f) {
    for (const auto& cloud : clouds) {
        auto* assembly = vtkAssembly::SafeDownCast(cloud);
        if (assembly == nullptr || !assembly->GetVisibility()) continue;
        vtkProp3DCollection* parts = assembly->GetParts();
        vtkCollectionSimpleIterator it;
        parts->InitTraversal(it);
        while (vtkProp3D* part = parts->GetNextProp3D(it)) {
            auto* actor = vtkActor::SafeDownCast(part);
            if (actor == nullptr || !actor->GetVisibility() || actor->GetMapper() == nullptr) continue;
            auto* poly = vtkPolyData::SafeDownCast(actor->GetMapper()->GetInput());
            if (poly != nullptr && poly->GetVerts() != nullptr) f(*poly->GetVerts());
        }
    }
}

// Draws at most `budget` points of the clouds: each chunk's poly-vertex cell is cut to the same
// fraction of its drawn ids (a prefix, which PointStreamActor keeps in a random order). Only a
// chunk whose cut changes is modified, so at rest nothing is uploaded again. Returns the points
// drawn; `available` gets the points there are to draw.
std::size_t applyPointBudget(const std::vector<vtkSmartPointer<vtkProp3D>>& clouds, std::size_t budget, std::size_t* available = nullptr) {
    std::size_t total = 0;
    forEachChunk(clouds, [&](vtkCellArray& verts) { total += static_cast<std::size_t>(verts.GetNumberOfConnectivityIds()); });
    if (available != nullptr) *available = total;
    const double fraction = budget == 0 || total <= budget ? 1.0 : static_cast<double>(budget) / static_cast<double>(total);
    std::size_t drawn = 0;
    forEachChunk(clouds, [&](vtkCellArray& verts) {
        if (verts.IsStorage64Bit()) return;  // not a PointStreamActor's
        const auto n = static_cast<std::size_t>(verts.GetNumberOfConnectivityIds());
        const auto m = fraction >= 1.0 ? n : static_cast<std::size_t>(static_cast<double>(n) * fraction);
        auto* offsets = verts.GetOffsetsArray32();
        const std::size_t now = offsets->GetNumberOfValues() > 1 ? static_cast<std::size_t>(offsets->GetValue(1)) : 0;
        drawn += m;
        if (now == m) return;
        offsets->Reset();
        offsets->InsertNextValue(0);
        if (m > 0) offsets->InsertNextValue(static_cast<vtkTypeInt32>(m));
        verts.Modified();
    });
    return drawn;
}

}  // namespace

void VtkViewport::setDefaultSurfaceFormat() {
    QSurfaceFormat format = QSurfaceFormat::defaultFormat();
    format.setRenderableType(QSurfaceFormat::OpenGL);
    format.setVersion(3, 2);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    format.setStencilBufferSize(0);
    format.setSamples(0);
    format.setAlphaBufferSize(8);
    QSurfaceFormat::setDefaultFormat(format);
}

VtkViewport::VtkViewport(QWidget* parent) : QWidget(parent), d_(std::make_unique<Impl>()) {
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(true);
    setMinimumSize(64, 64);
    // The native GL window fills the widget (viewport_surface.h); the widget keeps the focus.
    surface_ = new ViewportSurface(*this);
    QWidget* container = QWidget::createWindowContainer(surface_, this);
    container->setFocusPolicy(Qt::NoFocus);
    container->setMouseTracking(true);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(container);

    auto* window = d_->window.Get();
    window->SetReadyForRendering(false);  // until ensureContext gives it a context
    window->SetFrameBlitModeToNoBlit();   // paintFrame blits into the window's framebuffer
    window->SetMultiSamples(0);
    window->SetIsDirect(true);
    window->SetSupportsOpenGL(true);
    window->AddObserver(vtkCommand::WindowMakeCurrentEvent, callback(onMakeCurrent, d_.get()));
    window->AddObserver(vtkCommand::WindowIsCurrentEvent, callback(onIsCurrent, d_.get()));
    window->AddRenderer(d_->renderer);

    d_->renderer->SetBackground(0.13, 0.14, 0.16);
    d_->renderer->GetActiveCamera()->ParallelProjectionOff();

    d_->interactor->SetRenderWindow(window);
    d_->interactor->EnableRenderOff();
    d_->interactor->AddObserver(vtkCommand::RenderEvent, callback(onInteractorRender, this));
    d_->interactor->SetInteractorStyle(d_->trackball);
    d_->interactor->Initialize();

    d_->renderTimer.setSingleShot(true);
    connect(&d_->renderTimer, &QTimer::timeout, this, [this] { scheduleFrame(); });

    d_->pointPicker->SetTolerance(0.005);  // of the window's diagonal
    d_->pointPicker->PickFromListOn();
}

VtkViewport::~VtkViewport() {
    // Release VTK's GL objects while the context is still there.
    if (d_->context != nullptr) {
        d_->context->makeCurrent(surface_);
        d_->window->Finalize();
        d_->context->doneCurrent();
        delete d_->context;
        d_->context = nullptr;
        d_->surface = nullptr;
    }
    // The observers point into d_, whose members die one by one after this.
    d_->window->RemoveAllObservers();
    d_->interactor->RemoveAllObservers();
    d_->interactor->SetRenderWindow(nullptr);
}

QOpenGLContext* VtkViewport::ensureContext() {
    if (d_->context != nullptr) return d_->context;
    if (surface_->handle() == nullptr) surface_->create();
    auto context = std::make_unique<QOpenGLContext>();
    context->setFormat(surface_->requestedFormat());
    if (!context->create() || !context->makeCurrent(surface_)) return nullptr;
    d_->context = context.release();
    d_->surface = surface_;
    auto* window = d_->window.Get();
    window->SetReadyForRendering(true);
    window->SetOwnContext(0);
    window->OpenGLInitContext();
    syncSize();
    return d_->context;
}

void VtkViewport::syncSize() {
    d_->dpr = surface_->devicePixelRatio();
    const int w = std::max(1, static_cast<int>(std::lround(surface_->width() * d_->dpr)));
    const int h = std::max(1, static_cast<int>(std::lround(surface_->height() * d_->dpr)));
    const int* size = d_->window->GetSize();
    if (size[0] == w && size[1] == h) return;
    d_->window->SetSize(w, h);
    d_->interactor->SetSize(w, h);
    d_->interactor->InvokeEvent(vtkCommand::ConfigureEvent, nullptr);
}

void VtkViewport::paintFrame(unsigned framebuffer) {
    d_->sinceFrame.start();
    d_->renderTimer.stop();  // this frame shows whatever a deferred render was for
    syncSize();
    auto* window = d_->window.Get();
    const int* size = window->GetSize();
    auto* state = window->GetState();
    state->Reset();  // Qt may have changed GL behind VTK's cache: read it again
    state->Push();
    state->vtkglDepthFunc(GL_LEQUAL);  // VTK expects GL_LEQUAL
    if (d_->adaptiveBudget && d_->lastPaintMs > 0 && d_->pointsDrawn > 0) {
        // The last frame drew its whole budget in lastPaintMs: scale towards the target frame.
        // A dead band keeps the drawn set (and the chunks' index buffers) still while frames
        // are near the target.
        const double scale = std::clamp(kTargetFrameMs / std::max(d_->lastPaintMs, 1.0), 0.5, 2.0);
        // The budget binds when the frame drew all of it (each chunk's share is rounded down).
        const bool binding = d_->pointsDrawn + d_->pointBudget / 100 >= d_->pointBudget;
        if (scale < 0.8 || (scale > 1.25 && binding)) {
            const double next = static_cast<double>(d_->pointBudget) * scale;
            d_->pointBudget = static_cast<std::size_t>(std::clamp(next, 20'000.0, 100'000'000.0));
        }
    }
    std::size_t available = 0;
    d_->pointsDrawn = applyPointBudget(d_->clouds, d_->pointBudget, &available);
    window->Render();
    state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
    state->vtkglDrawBuffer(framebuffer == 0 ? GL_BACK : GL_COLOR_ATTACHMENT0);
    window->BlitDisplayFramebuffer(0, 0, 0, size[0], size[1], 0, 0, size[0], size[1], GL_COLOR_BUFFER_BIT, GL_NEAREST);
    // An opaque frame: Mesa would otherwise blend it with what is behind the window.
    state->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
    state->vtkglClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    state->vtkglClear(GL_COLOR_BUFFER_BIT);
    state->Pop();
    d_->lastPaintMs = static_cast<double>(d_->sinceFrame.nsecsElapsed()) / 1e6;
    // At rest the picture refines itself: a thinned frame that was quicker than the target asks
    // for another, whose budget grows (at most doubling), until every point shows or frames
    // reach the target. A board given at once is first drawn thin, then filled in.
    if (d_->adaptiveBudget && d_->pointsDrawn < available && d_->pointsDrawn + d_->pointBudget / 100 >= d_->pointBudget &&
        d_->lastPaintMs * 1.25 < kTargetFrameMs)
        render();
    emit frameRendered();
}

void VtkViewport::scheduleFrame() { surface_->requestUpdate(); }

bool VtkViewport::event(QEvent* event) {
    if (event->type() == QEvent::CursorChange) surface_->setCursor(cursor());
    return QWidget::event(event);
}

void VtkViewport::add(PointStreamActor& cloud) {
    vtkProp3D* prop = cloud.prop();
    if (std::find(d_->clouds.begin(), d_->clouds.end(), prop) != d_->clouds.end()) return;
    d_->clouds.emplace_back(prop);
    d_->renderer->AddViewProp(prop);
    render();
}

void VtkViewport::add(MeshActor& mesh) {
    vtkActor* actor = mesh.actor();
    for (const auto& m : d_->meshes)
        if (m.actor == actor) return;
    Impl::Mesh entry;
    entry.actor = actor;
    entry.faces = vtkSmartPointer<vtkPolyData>::New();
    entry.locator = vtkSmartPointer<vtkStaticCellLocator>::New();
    d_->meshes.push_back(std::move(entry));
    d_->renderer->AddActor(actor);
    render();
}

void VtkViewport::remove(PointStreamActor& cloud) {
    vtkProp3D* prop = cloud.prop();
    std::erase_if(d_->clouds, [prop](const auto& a) { return a == prop; });
    d_->renderer->RemoveViewProp(prop);
    render();
}

void VtkViewport::remove(MeshActor& mesh) {
    vtkActor* actor = mesh.actor();
    std::erase_if(d_->meshes, [actor](const Impl::Mesh& m) { return m.actor == actor; });
    d_->renderer->RemoveActor(actor);
    render();
}

void VtkViewport::setBackground(const QColor& colour) {
    d_->renderer->SetBackground(colour.redF(), colour.greenF(), colour.blueF());
    render();
}

void VtkViewport::setPointBudget(std::size_t points) {
    d_->pointBudget = points;
    d_->adaptiveBudget = false;
    render();
}

void VtkViewport::setAdaptivePointBudget(bool adaptive) {
    d_->adaptiveBudget = adaptive;
    if (adaptive && d_->pointBudget == 0) d_->pointBudget = kDefaultPointBudget;
    render();
}

bool VtkViewport::adaptivePointBudget() const noexcept { return d_->adaptiveBudget; }
std::size_t VtkViewport::pointBudget() const noexcept { return d_->pointBudget; }
std::size_t VtkViewport::pointsDrawnLastFrame() const noexcept { return d_->pointsDrawn; }
double VtkViewport::lastFrameMs() const noexcept { return d_->lastPaintMs; }

void VtkViewport::setInteractionMode(InteractionMode mode) {
    d_->mode = mode;
    if (mode == InteractionMode::TopDown) {
        d_->interactor->SetInteractorStyle(d_->topDown);
        setStandardView(StandardView::Top);
    } else {
        d_->interactor->SetInteractorStyle(d_->trackball);
    }
}

InteractionMode VtkViewport::interactionMode() const noexcept { return d_->mode; }

void VtkViewport::setOrthographic(bool orthographic) {
    auto* camera = d_->renderer->GetActiveCamera();
    if (orthographic == (camera->GetParallelProjection() != 0)) return;
    if (orthographic) {
        // Keep what is in view: the half-height the perspective frustum has at the focal point.
        const double halfAngle = camera->GetViewAngle() * 0.5 * std::numbers::pi / 180.0;
        camera->SetParallelScale(camera->GetDistance() * std::tan(halfAngle));
    }
    camera->SetParallelProjection(orthographic);
    d_->renderer->ResetCameraClippingRange();
    render();
}

bool VtkViewport::isOrthographic() const { return d_->renderer->GetActiveCamera()->GetParallelProjection() != 0; }

void VtkViewport::setStandardView(StandardView view) {
    // Direction of projection and view-up of each view (see StandardView).
    struct Pose {
        double dop[3];
        double up[3];
    };
    static constexpr Pose poses[] = {
        {{0, 1, 0}, {0, 0, 1}},   // Front
        {{0, -1, 0}, {0, 0, 1}},  // Back
        {{1, 0, 0}, {0, 0, 1}},   // Left
        {{-1, 0, 0}, {0, 0, 1}},  // Right
        {{0, 0, -1}, {0, 1, 0}},  // Top
        {{0, 0, 1}, {0, 1, 0}},   // Bottom
    };
    const Pose& pose = poses[static_cast<int>(view)];
    auto* camera = d_->renderer->GetActiveCamera();
    double focal[3];
    camera->GetFocalPoint(focal);
    const double distance = camera->GetDistance();
    camera->SetPosition(focal[0] - pose.dop[0] * distance, focal[1] - pose.dop[1] * distance, focal[2] - pose.dop[2] * distance);
    camera->SetViewUp(pose.up[0], pose.up[1], pose.up[2]);
    resetCamera();
}

void VtkViewport::resetCamera() {
    d_->renderer->ResetCamera();
    render();
}

void VtkViewport::resetCamera(const std::array<double, 6>& bounds) {
    double b[6];
    std::copy(bounds.begin(), bounds.end(), b);
    d_->renderer->ResetCamera(b);
    render();
}

std::array<double, 3> VtkViewport::cameraDirection() const {
    double dop[3];
    d_->renderer->GetActiveCamera()->GetDirectionOfProjection(dop);
    return {dop[0], dop[1], dop[2]};
}

std::array<double, 3> VtkViewport::cameraViewUp() const {
    double up[3];
    d_->renderer->GetActiveCamera()->GetViewUp(up);
    return {up[0], up[1], up[2]};
}

std::array<double, 3> VtkViewport::cameraFocalPoint() const {
    double f[3];
    d_->renderer->GetActiveCamera()->GetFocalPoint(f);
    return {f[0], f[1], f[2]};
}

std::optional<std::array<double, 3>> VtkViewport::groundPoint(QPoint pixel, double z) const {
    const int* size = d_->window->GetSize();
    auto [p1, p2] = pickRay(d_->renderer, pixel.x() * d_->dpr, size[1] - 1 - pixel.y() * d_->dpr);
    const double dz = p2[2] - p1[2];
    if (std::abs(dz) < 1e-12) return std::nullopt;
    const double t = (z - p1[2]) / dz;
    return std::array<double, 3>{p1[0] + t * (p2[0] - p1[0]), p1[1] + t * (p2[1] - p1[1]), z};
}

std::array<double, 3> VtkViewport::worldToWidget(const std::array<double, 3>& world) const {
    const int* size = d_->window->GetSize();
    d_->renderer->SetWorldPoint(world[0], world[1], world[2], 1.0);
    d_->renderer->WorldToDisplay();
    double dp[3];
    d_->renderer->GetDisplayPoint(dp);
    return {dp[0] / d_->dpr, (size[1] - 1 - dp[1]) / d_->dpr, dp[2]};
}

void VtkViewport::addProp(vtkProp* prop) {
    d_->renderer->AddViewProp(prop);
    render();
}

void VtkViewport::removeProp(vtkProp* prop) {
    d_->renderer->RemoveViewProp(prop);
    render();
}

std::optional<PickHit> VtkViewport::pickPoint(QPoint pixel) const {
    if (d_->clouds.empty()) return std::nullopt;
    const int* size = d_->window->GetSize();
    const double x = pixel.x() * d_->dpr;
    const double y = size[1] - 1 - pixel.y() * d_->dpr;
    auto* picker = d_->pointPicker.Get();
    picker->InitializePickList();
    for (const auto& prop : d_->clouds) picker->AddPickList(prop);
    if (picker->Pick(x, y, 0.0, d_->renderer) == 0 || picker->GetPointId() < 0) return std::nullopt;
    PickHit hit;
    // The id within the picked chunk (in arrival order), plus the chunk's first id in the cloud.
    vtkIdType base = 0, local = picker->GetPointId();
    if (vtkDataSet* chunk = picker->GetDataSet()) {
        vtkFieldData* fields = chunk->GetFieldData();
        if (auto* a = vtkIdTypeArray::SafeDownCast(fields->GetArray(PointStreamActor::kIdBaseArray))) base = a->GetValue(0);
        if (auto* order = vtkTypeInt32Array::SafeDownCast(fields->GetArray(PointStreamActor::kOrderArray));
            order != nullptr && local < order->GetNumberOfValues())
            local = order->GetValue(local);
    }
    hit.id = base + local;
    picker->GetPickPosition(hit.position.data());
    return hit;
}

std::optional<PickHit> VtkViewport::pickFace(QPoint pixel) const {
    if (d_->meshes.empty()) return std::nullopt;
    const int* size = d_->window->GetSize();
    auto [p1, p2] = pickRay(d_->renderer, pixel.x() * d_->dpr, size[1] - 1 - pixel.y() * d_->dpr);
    std::optional<PickHit> best;
    double bestT = std::numeric_limits<double>::infinity();
    for (auto& mesh : d_->meshes) {
        if (!mesh.actor->GetVisibility()) continue;
        vtkPolyData* poly = meshOf(mesh.actor);
        if (poly == nullptr || poly->GetNumberOfPolys() == 0) continue;
        // (Re)build the search tree when the mesh's positions or triangles changed.
        const vtkMTimeType t = geometryTime(poly);
        if (t > mesh.builtAt || mesh.faces->GetPoints() != poly->GetPoints() || mesh.faces->GetPolys() != poly->GetPolys()) {
            mesh.faces->Initialize();
            mesh.faces->SetPoints(poly->GetPoints());
            mesh.faces->SetPolys(poly->GetPolys());
            mesh.locator->SetDataSet(mesh.faces);
            mesh.locator->FreeSearchStructure();
            mesh.locator->BuildLocator();
            mesh.builtAt = geometryTime(poly);
        }
        // Actors are not transformed here: the ray is in the mesh's own coordinates.
        double tHit = 0.0, x[3], pcoords[3];
        int subId = 0;
        vtkIdType cellId = -1;
        if (mesh.locator->IntersectWithLine(p1.data(), p2.data(), 0.0, tHit, x, pcoords, subId, cellId) && cellId >= 0 &&
            tHit < bestT) {
            bestT = tHit;
            best = PickHit{cellId, {x[0], x[1], x[2]}};
        }
    }
    return best;
}

void VtkViewport::prepare() {
    if (ensureContext() == nullptr || !d_->context->makeCurrent(surface_)) return;
    syncSize();
    // One frame with a point of a cloud, a face of a mesh and a text label, each as the real
    // ones are drawn: VTK builds their shader programs (and loads the font) and Mesa compiles
    // them now, not in the first frame a page shows.
    PointStreamActor cloud;
    const std::array<float, 3> point{0, 0, 0};
    cloud.append(point, Rgb{128, 128, 128});
    MeshActor mesh;
    const std::array<float, 9> corners{0, 0, 0, 1, 0, 0, 0, 1, 0};
    const std::array<std::uint32_t, 3> face{0, 1, 2};
    const std::array<std::int32_t, 1> label{0};
    mesh.setMesh(corners, face, label);
    vtkNew<vtkBillboardTextActor3D> text;  // the board overlay's numbers
    text->SetInput("0");
    d_->renderer->AddViewProp(cloud.prop());
    d_->renderer->AddActor(mesh.actor());
    d_->renderer->AddViewProp(text);
    d_->window->GetState()->Reset();
    d_->window->Render();
    d_->renderer->RemoveViewProp(cloud.prop());
    d_->renderer->RemoveActor(mesh.actor());
    d_->renderer->RemoveViewProp(text);
}

QImage VtkViewport::grab() {
    // Rendered into VTK's own framebuffer and read back from there: it holds the frame whether
    // or not the window is on screen.
    if (ensureContext() == nullptr || !d_->context->makeCurrent(surface_)) return {};
    syncSize();
    auto* window = d_->window.Get();
    d_->pointsDrawn = applyPointBudget(d_->clouds, d_->pointBudget);
    window->GetState()->Reset();
    window->Render();
    const int* size = window->GetSize();
    vtkNew<vtkUnsignedCharArray> pixels;
    if (!window->GetRGBACharPixelData(0, 0, size[0] - 1, size[1] - 1, 1, pixels)) return {};
    QImage image(size[0], size[1], QImage::Format_RGBA8888);
    const auto* src = pixels->GetPointer(0);
    const auto rowBytes = static_cast<std::size_t>(4 * size[0]);
    for (int y = 0; y < size[1]; ++y)  // VTK's rows run bottom up
        std::memcpy(image.scanLine(size[1] - 1 - y), src + static_cast<std::size_t>(y) * rowBytes, rowBytes);
    image.setDevicePixelRatio(d_->dpr);
    surface_->requestUpdate();  // the window shows this frame too
    return image.convertToFormat(QImage::Format_RGB32);
}

QImage grabWithViewports(QWidget* window) {
    QImage image = window->grab().toImage();
    QPainter painter(&image);
    for (VtkViewport* view : window->findChildren<VtkViewport*>()) {
        if (!view->isVisible() || view->visibleRegion().isEmpty()) continue;
        const QImage frame = view->grab();
        if (!frame.isNull()) painter.drawImage(QRect(view->mapTo(window, QPoint(0, 0)), view->size()), frame);
    }
    return image;
}

void VtkViewport::render() {
    // Many calls (a block of points per head, a camera change) make one frame, and a frame
    // starts at most once per frame interval (viewport_impl.h): a QWidget::update() alone
    // coalesces calls but paints again as soon as the last paint ends.
    if (d_->renderTimer.isActive()) return;
    const double interval = std::clamp(2.0 * d_->lastPaintMs, 16.0, 250.0);
    const double since = d_->sinceFrame.isValid() ? static_cast<double>(d_->sinceFrame.elapsed()) : interval;
    if (since >= interval) {
        scheduleFrame();
        return;
    }
    d_->renderTimer.start(static_cast<int>(std::ceil(interval - since)));
}

vtkRenderer* VtkViewport::renderer() const noexcept { return d_->renderer; }
vtkGenericOpenGLRenderWindow* VtkViewport::renderWindow() const noexcept { return d_->window; }

}  // namespace lithoscan::ui
