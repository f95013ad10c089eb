// Qt Test of ui/viewport: the VTK viewport really renders in a Qt 6 window (DESIGN.md section
// 4's recipe), streamed clouds show every head's colour, meshes show their face labels'
// colours and recolour in place, the camera modes and standard views point where they say,
// picking finds faces and points and misses the background, and appending grows the cloud's
// arrays geometrically.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <QAction>
#include <QApplication>
#include <QGuiApplication>
#include <QImage>
#include <QVBoxLayout>
#include <QWindow>
#include <QSignalSpy>

#include <vtkBillboardTextActor3D.h>
#include <vtkPropCollection.h>
#include <vtkRenderer.h>

#include <xcb/xcb.h>

#include <cstdlib>
#include <QTest>

#include "geometry/head.h"
#include "viewport/board_overlay.h"
#include "viewport/mesh_actor.h"
#include "viewport/point_feeder.h"
#include "viewport/point_stream.h"
#include "viewport/vtk_viewport.h"

using lithoscan::Head;
using namespace lithoscan::ui;

namespace {

bool near(QRgb p, Rgb c, int tol) {
    return std::abs(qRed(p) - c.r) <= tol && std::abs(qGreen(p) - c.g) <= tol && std::abs(qBlue(p) - c.b) <= tol;
}

// Pixels within `tol` of a colour in every channel.
qsizetype countNear(const QImage& image, Rgb c, int tol = 12) {
    const QImage img = image.convertToFormat(QImage::Format_RGB32);
    qsizetype n = 0;
    for (int y = 0; y < img.height(); ++y) {
        const auto* row = reinterpret_cast<const QRgb*>(img.constScanLine(y));
        for (int x = 0; x < img.width(); ++x) n += near(row[x], c, tol) ? 1 : 0;
    }
    return n;
}

// Pixels whose channel `channel` (0 red, 1 green, 2 blue) exceeds both others by 60.
qsizetype countDominant(const QImage& image, int channel) {
    const QImage img = image.convertToFormat(QImage::Format_RGB32);
    qsizetype n = 0;
    for (int y = 0; y < img.height(); ++y) {
        const auto* row = reinterpret_cast<const QRgb*>(img.constScanLine(y));
        for (int x = 0; x < img.width(); ++x) {
            const int c[3] = {qRed(row[x]), qGreen(row[x]), qBlue(row[x])};
            const int a = c[(channel + 1) % 3], b = c[(channel + 2) % 3];
            n += (c[channel] > a + 60 && c[channel] > b + 60) ? 1 : 0;
        }
    }
    return n;
}

bool allOneColour(const QImage& image) {
    const QImage img = image.convertToFormat(QImage::Format_RGB32);
    const QRgb first = img.pixel(0, 0);
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x)
            if (img.pixel(x, y) != first) return false;
    return true;
}

// A flat n x n grid of squares in z = 0 over [-size/2, size/2]^2, two triangles per square,
// counter-clockwise seen from +z. Faces of the left half (x < 0) get label 1, the others 2.
struct Grid {
    std::vector<float> xyz;
    std::vector<std::uint32_t> triangles;
    std::vector<std::int32_t> labels;
};

Grid flatGrid(int n, float size) {
    Grid g;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            g.xyz.push_back(-size / 2 + size * static_cast<float>(i) / static_cast<float>(n));
            g.xyz.push_back(-size / 2 + size * static_cast<float>(j) / static_cast<float>(n));
            g.xyz.push_back(0.0f);
        }
    auto v = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const std::int32_t label = 2 * i < n ? 1 : 2;
            g.triangles.insert(g.triangles.end(), {v(i, j), v(i + 1, j), v(i + 1, j + 1)});
            g.triangles.insert(g.triangles.end(), {v(i, j), v(i + 1, j + 1), v(i, j + 1)});
            g.labels.insert(g.labels.end(), {label, label});
        }
    return g;
}

bool close(const std::array<double, 3>& a, std::array<double, 3> b, double tol = 1e-6) {
    for (int k = 0; k < 3; ++k)
        if (std::abs(a[static_cast<std::size_t>(k)] - b[static_cast<std::size_t>(k)]) > tol) return false;
    return true;
}

constexpr Rgb kRed{220, 40, 40};
constexpr Rgb kBlue{40, 60, 220};
constexpr Rgb kGreen{40, 200, 60};

}  // namespace

class TestViewport : public QObject {
    Q_OBJECT

public:
    static void initMain() { VtkViewport::setDefaultSurfaceFormat(); }

private:
    // A shown, exposed viewport.
    static void show(VtkViewport& view) {
        view.resize(480, 360);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
    }

private slots:
    void streamedCloudShowsEveryHead() {
        VtkViewport view;
        show(view);
        PointStreamActor cloud;
        view.add(cloud);
        // 200k points in blocks of 10k; head h fills its own quadrant of a 100 x 100 mm patch.
        std::mt19937 rng(15);
        std::uniform_real_distribution<float> unit(0.0f, 1.0f);
        std::vector<float> block;
        for (int b = 0; b < 20; ++b) {
            const int h = b % 4;
            block.clear();
            for (int i = 0; i < 10'000; ++i) {
                block.push_back(50.0f * static_cast<float>(h % 2) + 50.0f * unit(rng));
                block.push_back(50.0f * static_cast<float>(h / 2) + 50.0f * unit(rng));
                block.push_back(0.5f * unit(rng));
            }
            cloud.append(block, lithoscan::headFromIndex(h));
            if (b == 0) {
                // The first block is on screen, alone; later blocks must reach a view that has
                // already drawn the cloud.
                view.setStandardView(StandardView::Top);
                view.resetCamera({0.0, 100.0, 0.0, 100.0, 0.0, 1.0});
                const QImage first = view.grab();
                QVERIFY(countNear(first, headColour(Head::A)) > 100);
                QCOMPARE(countNear(first, headColour(Head::B)), qsizetype{0});
            }
        }
        QCOMPARE(cloud.size(), std::size_t{200'000});
        const QImage frame = view.grab();
        QVERIFY(!frame.isNull());
        QVERIFY(frame.save(QStringLiteral(LITHOSCAN_VIEWPORT_SCREENSHOT)));
        QVERIFY(!allOneColour(frame));
        const qsizetype pixels = frame.width() * frame.height();
        for (Head h : {Head::A, Head::B, Head::C, Head::D}) {
            const qsizetype n = countNear(frame, headColour(h));
            QVERIFY2(n > pixels / 20,
                     qPrintable(QStringLiteral("head %1: %2 of %3 pixels").arg(lithoscan::headLetter(h)).arg(n).arg(pixels)));
        }
    }

    // A board fed a slice per tick: the first slice at once, every point (in its colour and
    // order) once it has finished, and a new feed replaces one still running.
    void feederAppendsALargeCloudOverSeveralFrames() {
        VtkViewport view;
        show(view);
        PointStreamActor cloud;
        view.add(cloud);
        PointFeeder feeder(cloud, view);
        feeder.setSlice(50'000);
        QSignalSpy finished(&feeder, &PointFeeder::finished);
        const std::size_t n = 180'000;
        std::vector<float> xyz(3 * n);
        std::vector<std::uint8_t> rgb(3 * n);
        for (std::size_t i = 0; i < n; ++i) {
            xyz[3 * i] = static_cast<float>(i % 600) * 0.1f;
            xyz[3 * i + 1] = static_cast<float>(i / 600) * 0.1f;
            rgb[3 * i] = i < n / 2 ? 230 : 40;  // red, then blue
            rgb[3 * i + 2] = i < n / 2 ? 40 : 240;
        }
        feeder.feed(xyz, rgb);
        QCOMPARE(cloud.size(), std::size_t{50'000});
        QVERIFY(feeder.feeding());
        QVERIFY(finished.wait(5000));
        QCOMPARE(cloud.size(), n);
        QVERIFY(!feeder.feeding());
        view.setStandardView(StandardView::Top);
        view.resetCamera({0.0, 60.0, 0.0, 30.0, 0.0, 1.0});
        const QImage frame = view.grab();
        QVERIFY(countNear(frame, Rgb{230, 0, 40}) > 100);
        QVERIFY(countNear(frame, Rgb{40, 0, 240}) > 100);

        // A new feed while one runs: the cloud holds the new points only, and stop() keeps what is there.
        feeder.feed(xyz, rgb);
        feeder.feed(std::vector<float>(xyz.begin(), xyz.begin() + 3 * 70'000), std::vector<std::uint8_t>(rgb.begin(), rgb.begin() + 3 * 70'000));
        QCOMPARE(cloud.size(), std::size_t{50'000});
        QVERIFY(finished.wait(5000));
        QCOMPARE(cloud.size(), std::size_t{70'000});
        feeder.feed(xyz, rgb);
        feeder.stop();
        QCOMPARE(cloud.size(), std::size_t{50'000});
        QVERIFY(!feeder.feeding());
        QTest::qWait(3 * PointFeeder::kTickMs);
        QCOMPARE(cloud.size(), std::size_t{50'000});
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, feeder.feed(xyz, std::vector<std::uint8_t>(3)));
    }

    // The board overlay's numbers: one label actor a box, in its colour; a lasso stroke or a new
    // selection (a rebuild each) keeps the same actors, so their text is not rendered again.
    void overlayKeepsItsLabelsAcrossRebuilds() {
        VtkViewport view;
        show(view);
        BoardOverlay overlay(view);
        overlay.setBoard(100, 50);
        auto labels = [&] {
            std::vector<vtkBillboardTextActor3D*> out;
            vtkPropCollection* props = view.renderer()->GetViewProps();
            props->InitTraversal();
            while (vtkProp* p = props->GetNextProp())
                if (auto* t = vtkBillboardTextActor3D::SafeDownCast(p)) out.push_back(t);
            return out;
        };
        std::vector<OverlayBox> boxes;
        for (int i = 0; i < 3; ++i) boxes.push_back({10.0 + 30 * i, 10, 30.0 + 30 * i, 30, std::to_string(i + 1), Rgb{150, 200, 255}});
        overlay.setBoxes(boxes);
        const auto first = labels();
        QCOMPARE(first.size(), std::size_t{3});
        QCOMPARE(std::string(first[1]->GetInput()), std::string("2"));
        overlay.setLasso({{5, 5}, {40, 5}, {40, 40}});
        boxes[1].colour = Rgb{255, 255, 255};  // selected
        overlay.setBoxes(boxes);
        QVERIFY(labels() == first);
        view.setStandardView(StandardView::Top);
        view.resetCamera({0.0, 100.0, 0.0, 50.0, 0.0, 1.0});
        QVERIFY(countNear(view.grab(), Rgb{255, 230, 0}, 20) > 20);  // the lasso's line
        boxes.pop_back();
        overlay.setBoxes(boxes);
        QCOMPARE(labels().size(), std::size_t{2});
        overlay.setBoxes({});
        QVERIFY(labels().empty());
    }

    // The viewport draws in a native GL window; the keyboard must stay with the main window: a
    // click in the view focuses the viewport widget in an active window, a shortcut typed then
    // still triggers, and on X11 the GL window does not take key events (X passes them on).
    void aClickInTheViewLeavesTheShortcutsWorking() {
        QWidget top;
        auto* layout = new QVBoxLayout(&top);
        auto* view = new VtkViewport(&top);
        layout->addWidget(view);
        auto* action = new QAction(&top);
        action->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_K));
        top.addAction(action);
        int triggered = 0;
        connect(action, &QAction::triggered, &top, [&] { ++triggered; });
        top.resize(480, 360);
        top.show();
        QVERIFY(QTest::qWaitForWindowExposed(&top));
        QWindow* surface = nullptr;
        for (QWindow* w : QGuiApplication::allWindows())
            if (w != top.windowHandle() && w->surfaceType() == QSurface::OpenGLSurface && w->isVisible()) surface = w;
        QVERIFY(surface != nullptr);
        QTRY_VERIFY(surface->isExposed());
        QVERIFY(!view->grab().isNull());

        QTest::mouseClick(surface, Qt::LeftButton, {}, QPoint(100, 100));
        QTRY_COMPARE(QApplication::focusWidget(), static_cast<QWidget*>(view));
        QCOMPARE(QApplication::activeWindow(), &top);
        QTest::keyClick(top.windowHandle(), Qt::Key_K, Qt::ControlModifier);
        QCOMPARE(triggered, 1);

        if (auto* x11 = qGuiApp->nativeInterface<QNativeInterface::QX11Application>()) {
            xcb_connection_t* c = x11->connection();
            const auto id = static_cast<xcb_window_t>(surface->winId());
            xcb_get_window_attributes_reply_t* a = xcb_get_window_attributes_reply(c, xcb_get_window_attributes(c, id), nullptr);
            QVERIFY(a != nullptr);
            const std::uint32_t mask = a->your_event_mask;
            std::free(a);
            QCOMPARE(mask & std::uint32_t{XCB_EVENT_MASK_KEY_PRESS | XCB_EVENT_MASK_KEY_RELEASE}, std::uint32_t{0});
            QVERIFY(mask & std::uint32_t{XCB_EVENT_MASK_BUTTON_PRESS});  // the mouse still comes here
        }
    }

    void appendingGrowsGeometrically() {
        PointStreamActor cloud;
        std::vector<float> block(3 * 10'000, 1.0f);
        const int blocks = 100;
        for (int b = 0; b < blocks; ++b) {
            cloud.append(block, Rgb{1, 2, 3});
            QCOMPARE(cloud.size(), std::size_t(b + 1) * 10'000);
            QVERIFY(cloud.capacity() >= cloud.size());
            QVERIFY2(cloud.capacity() < 4 * cloud.size(),
                     qPrintable(QStringLiteral("capacity %1 for %2").arg(cloud.capacity()).arg(cloud.size())));
        }
        // Doubling or more: about log2(blocks) reallocations, not one per block.
        QVERIFY2(cloud.reallocations() <= 10, qPrintable(QString::number(cloud.reallocations())));
        const std::size_t capacity = cloud.capacity();
        const std::size_t reallocations = cloud.reallocations();
        cloud.clear();
        QCOMPARE(cloud.size(), std::size_t{0});
        QCOMPARE(cloud.capacity(), capacity);
        std::vector<std::uint8_t> rgb(block.size(), 7);
        cloud.append(block, rgb);
        QCOMPARE(cloud.size(), std::size_t{10'000});
        QCOMPARE(cloud.reallocations(), reallocations);  // clear() kept the memory
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, cloud.append(block, std::span(rgb).first(3)));
    }

    void displayBudgetDrawsARegularSubset() {
        PointStreamActor cloud;
        cloud.setDisplayBudget(50'000);
        std::vector<float> block(3 * 10'000, 1.0f);
        for (int b = 0; b < 20; ++b) {
            cloud.append(block, Rgb{1, 2, 3});
            QVERIFY(cloud.drawnCount() <= 50'000);
        }
        QCOMPARE(cloud.size(), std::size_t{200'000});
        QCOMPARE(cloud.drawnCount(), std::size_t{50'000});  // every 4th point
        cloud.setDisplayBudget(0);
        QCOMPARE(cloud.drawnCount(), std::size_t{200'000});
        cloud.setDisplayBudget(30'000);
        QCOMPARE(cloud.drawnCount(), std::size_t{25'000});  // every 8th
        cloud.clear();
        QCOMPARE(cloud.drawnCount(), std::size_t{0});
    }

    void meshShowsAndRecoloursFaceLabels() {
        VtkViewport view;
        show(view);
        const Grid g = flatGrid(20, 100.0f);
        MeshActor mesh;
        LabelColours colours;
        colours.colours = {{1, kRed}, {2, kBlue}};
        mesh.setMesh(g.xyz, g.triangles, g.labels, colours);
        QCOMPARE(mesh.faceCount(), g.labels.size());
        view.add(mesh);
        view.setStandardView(StandardView::Top);
        const QImage before = view.grab();
        const qsizetype pixels = before.width() * before.height();
        QVERIFY(countDominant(before, 0) > pixels / 10);  // red half
        QVERIFY(countDominant(before, 2) > pixels / 10);  // blue half
        QCOMPARE(countDominant(before, 1), qsizetype{0});

        colours.colours[2] = kGreen;
        mesh.setFaceLabels(g.labels, colours);
        QCOMPARE(mesh.faceColour(g.labels.size() - 1), kGreen);
        const QImage after = view.grab();
        QVERIFY(countDominant(after, 0) > pixels / 10);
        QCOMPARE(countDominant(after, 2), qsizetype{0});
        QVERIFY(countDominant(after, 1) > pixels / 10);
        QVERIFY(after != before);
    }

    void cameraModesAndStandardViews() {
        VtkViewport view;
        show(view);
        const Grid g = flatGrid(4, 100.0f);
        MeshActor mesh;
        mesh.setMesh(g.xyz, g.triangles);
        view.add(mesh);

        const std::pair<StandardView, std::array<double, 3>> views[] = {
            {StandardView::Front, {0, 1, 0}},  {StandardView::Back, {0, -1, 0}}, {StandardView::Left, {1, 0, 0}},
            {StandardView::Right, {-1, 0, 0}}, {StandardView::Top, {0, 0, -1}},  {StandardView::Bottom, {0, 0, 1}}};
        for (const auto& [v, dop] : views) {
            view.setStandardView(v);
            QVERIFY(close(view.cameraDirection(), dop));
        }

        QVERIFY(!view.isOrthographic());
        view.setOrthographic(true);
        QVERIFY(view.isOrthographic());

        // Top-down: looking down -z, y up; a left drag pans and never rotates.
        view.setStandardView(StandardView::Front);
        view.setInteractionMode(InteractionMode::TopDown);
        QCOMPARE(view.interactionMode(), InteractionMode::TopDown);
        QVERIFY(close(view.cameraDirection(), {0, 0, -1}));
        QVERIFY(close(view.cameraViewUp(), {0, 1, 0}));
        view.grab();
        const auto focal = view.cameraFocalPoint();
        QTest::mousePress(&view, Qt::LeftButton, {}, QPoint(240, 180));
        QTest::mouseMove(&view, QPoint(300, 220));
        QTest::mouseRelease(&view, Qt::LeftButton, {}, QPoint(300, 220));
        QVERIFY(close(view.cameraDirection(), {0, 0, -1}));
        QVERIFY(!close(view.cameraFocalPoint(), focal, 1e-3));

        // Trackball: the same drag rotates the camera.
        view.setInteractionMode(InteractionMode::Trackball);
        QCOMPARE(view.interactionMode(), InteractionMode::Trackball);
        QTest::mousePress(&view, Qt::LeftButton, {}, QPoint(240, 180));
        QTest::mouseMove(&view, QPoint(300, 220));
        QTest::mouseRelease(&view, Qt::LeftButton, {}, QPoint(300, 220));
        QVERIFY(!close(view.cameraDirection(), {0, 0, -1}, 1e-3));
    }

    void pickingFindsFacesAndPointsAndMissesBackground() {
        VtkViewport view;
        show(view);
        const Grid g = flatGrid(10, 100.0f);
        MeshActor mesh;
        mesh.setMesh(g.xyz, g.triangles);
        view.add(mesh);
        view.setStandardView(StandardView::Top);
        view.grab();

        const QPoint centre(view.width() / 2, view.height() / 2);
        const auto face = view.pickFace(centre);
        QVERIFY(face.has_value());
        QVERIFY(face->id >= 0 && face->id < static_cast<std::int64_t>(mesh.faceCount()));
        // The hit lies on that face (within its bounding box) near the middle of the square.
        const auto f = static_cast<std::size_t>(face->id);
        for (int k = 0; k < 2; ++k) {
            float lo = 1e9f, hi = -1e9f;
            for (int c = 0; c < 3; ++c) {
                const float x = g.xyz[3 * g.triangles[3 * f + static_cast<std::size_t>(c)] + static_cast<std::size_t>(k)];
                lo = std::min(lo, x);
                hi = std::max(hi, x);
            }
            const double p = face->position[static_cast<std::size_t>(k)];
            QVERIFY(p >= lo - 1e-3 && p <= hi + 1e-3);
            QVERIFY(std::abs(p) < 10.0);
        }
        QVERIFY(!view.pickFace(QPoint(2, 2)).has_value());
        // Recolouring (an annotation stroke) keeps faces where they were.
        const std::uint32_t stroke[] = {static_cast<std::uint32_t>(face->id)};
        mesh.paintFaces(stroke, kRed);
        view.grab();
        const auto again = view.pickFace(centre);
        QVERIFY(again.has_value());
        QCOMPARE(again->id, face->id);

        // Points: a lone point above the square's centre is found there, not at the corner.
        PointStreamActor cloud;
        const float xyz[] = {30.0f, 30.0f, 1.0f, 0.0f, 0.0f, 1.0f};
        cloud.append(xyz, Head::B);
        view.add(cloud);
        view.grab();
        const auto point = view.pickPoint(centre);
        QVERIFY(point.has_value());
        QCOMPARE(point->id, std::int64_t{1});
        QVERIFY(!view.pickPoint(QPoint(2, 2)).has_value());
    }

    void pickingALargeCloudNamesPointsByArrival() {
        // 160k points: the first chunk (131072) is full and stores its points shuffled for the
        // point budget; a pick still names a point by the order it was appended in.
        VtkViewport view;
        show(view);
        PointStreamActor cloud;
        constexpr int side = 400;
        std::vector<float> xyz;
        for (int i = 0; i < side * side; ++i) {
            xyz.push_back(100.0f * static_cast<float>(i % side) / side);
            xyz.push_back(100.0f * static_cast<float>(i / side) / side);
            xyz.push_back(0.0f);
        }
        cloud.append(xyz, Head::A);
        QVERIFY(cloud.chunkCount() >= 2);
        view.add(cloud);
        view.setStandardView(StandardView::Top);
        view.resetCamera({0.0, 100.0, 0.0, 100.0, 0.0, 1.0});
        // Every point, then a budget on the settled cloud: the last chunk, partly filled, is
        // thinned evenly like the full one, so the picture still reaches the grid's last row (a
        // prefix of that chunk in arrival order cut the top eighth of the grid off).
        auto rowsWithPoints = [&](const QImage& image) {
            int first = image.height(), last = -1;
            for (int y = 0; y < image.height(); ++y) {
                if (countNear(image.copy(0, y, image.width(), 1), headColour(Head::A)) == 0) continue;
                first = std::min(first, y);
                last = std::max(last, y);
            }
            return std::pair{first, last};
        };
        view.setPointBudget(0);
        const auto all = rowsWithPoints(view.grab());
        cloud.settle();
        QVERIFY(cloud.settled());
        view.setPointBudget(50'000);
        const auto thinned = rowsWithPoints(view.grab());
        QVERIFY(view.pointsDrawnLastFrame() <= view.pointBudget());
        QVERIFY2(std::abs(thinned.first - all.first) <= 3 && std::abs(thinned.second - all.second) <= 3,
                 qPrintable(QStringLiteral("rows %1-%2 drawn, %3-%4 with every point").arg(thinned.first).arg(thinned.second).arg(all.first).arg(all.second)));
        QVERIFY_THROWS_EXCEPTION(std::logic_error, cloud.append(std::span<const float>(xyz).first(3), Head::A));
        for (const QPoint p : {QPoint(view.width() / 3, view.height() / 3), QPoint(view.width() / 2, view.height() / 2)}) {
            const auto hit = view.pickPoint(p);
            QVERIFY(hit.has_value());
            QVERIFY(hit->id >= 0 && hit->id < side * side);
            const auto i = static_cast<std::size_t>(hit->id);
            for (std::size_t k = 0; k < 3; ++k) QVERIFY(std::abs(xyz[3 * i + k] - hit->position[k]) < 1e-4);
        }
        cloud.clear();
        QVERIFY(!cloud.settled());
        cloud.append(std::span<const float>(xyz).first(3), Head::A);
        QCOMPARE(cloud.size(), std::size_t{1});
    }
};

QTEST_MAIN(TestViewport)
#include "test_viewport.moc"
