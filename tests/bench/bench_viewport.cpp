// The viewport (issue 15, "Viewport"): how fast points go into the scan page's viewport, how long
// the UI thread stalls, and what a frame costs at 10 M points and at a 1 M triangle mesh, on the
// real application code. Prints figures and their ratios to the targets; never pass/fail.
//
//   bench_viewport [--artifacts N (24)] [--speed S (10000)] [--points P (10000000)]
//                  [--triangles T (1000000)] [--no-session] [--trace]
//
// 1. Session: a ui::MainWindow with the demo options (a board of N tools, the simulator at
//    speed S, i.e. as fast as the links go) calibrates and scans by itself; the grouping is
//    numbered and confirmed as a user would, and processing runs. A 5 ms QTimer on the UI thread
//    measures its own lateness: the longest stall while scanning and while processing (target
//    50 ms). Points per second taken into the viewport = ScanController::pointsTaken over the
//    scan's time (target 1 M/s).
// 2. Stream: P points fed into four PointStreamActors with the scan page's display budget (1.5 M
//    per head) in blocks of 10k per head from a 0 ms timer, each block followed by render():
//    the rate the viewport takes points in, with the stall and the frames while it does.
// 3. Frames at rest with P points (the camera turned each frame), and with a T triangle
//    MeshActor (a subdivided sphere), its first frame and the first pickFace (the locator).
//
// It needs a display: without DISPLAY it runs itself again under `xvfb-run -a`.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <QApplication>
#include <QElapsedTimer>
#include <QEvent>
#include <QLineEdit>
#include <QPushButton>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QThread>
#include <QTimer>

#include "controllers/grouping_model.h"
#include "controllers/processing_queue.h"
#include "controllers/scan_controller.h"
#include "main/main_window.h"
#include "viewport/mesh_actor.h"
#include "viewport/point_stream.h"
#include "viewport/vtk_viewport.h"

using namespace lithoscan;
using namespace lithoscan::ui;

namespace {

constexpr double kStallTargetMs = 50;
constexpr double kPointsTarget = 1e6;  // points per second

double nowMs() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

// With --trace: every event the UI thread dispatches from its loop, timed, and the longest of
// each phase named by its receiver (class, object name, parent) and event type, so that a
// stall says where it came from. Nested dispatches count in their outermost event.
class TracingApplication : public QApplication {
public:
    using QApplication::QApplication;
    bool tracing = false;
    std::string phase;
    bool notify(QObject* receiver, QEvent* event) override {
        if (!tracing || depth_ > 0 || QThread::currentThread() != thread()) return QApplication::notify(receiver, event);
        ++depth_;
        const double t0 = nowMs();
        const bool r = QApplication::notify(receiver, event);
        const double ms = nowMs() - t0;
        --depth_;
        if (ms > 20 && !phase.empty()) {
            auto name = [](const QObject* o) {
                if (!o) return std::string("-");
                std::string n = o->metaObject()->className();
                if (!o->objectName().isEmpty()) n.append(1, '#').append(o->objectName().toStdString());
                return n;
            };
            auto& list = longest_[phase];
            std::string what = name(receiver);
            what.append(" in ").append(name(receiver->parent())).append(", event ").append(std::to_string(event->type()));
            list.emplace_back(ms, std::move(what));
            std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
            if (list.size() > 10) list.pop_back();
        }
        return r;
    }
    void print() const {
        for (const auto& [ph, list] : longest_) {
            std::printf("  trace %s: the longest events\n", ph.c_str());
            for (const auto& [ms, what] : list) std::printf("    %8.1f ms  %s\n", ms, what.c_str());
        }
    }

private:
    int depth_ = 0;
    std::map<std::string, std::vector<std::pair<double, std::string>>> longest_;
};

TracingApplication* tracer() { return static_cast<TracingApplication*>(QCoreApplication::instance()); }

// A timer at a short interval on the UI thread that records how late it fires: the longest
// stall of the event loop, per phase.
class StallProbe : public QObject {
public:
    explicit StallProbe(int intervalMs = 5) : interval_(intervalMs) {
        timer_.setTimerType(Qt::PreciseTimer);
        timer_.setInterval(intervalMs);
        connect(&timer_, &QTimer::timeout, this, [this] {
            const double t = nowMs();
            if (last_ > 0 && !phase_.empty()) {
                Phase& p = phases_[phase_];
                const double late = t - last_ - interval_;
                p.worst = std::max(p.worst, late);
                p.over += late > kStallTargetMs;
                ++p.ticks;
            }
            last_ = t;
        });
        timer_.start();
    }
    void setPhase(const std::string& phase) {
        phase_ = phase;
        tracer()->phase = phase;
        last_ = 0;
    }
    double worst(const std::string& phase) const {
        auto it = phases_.find(phase);
        return it == phases_.end() ? 0 : it->second.worst;
    }
    int over(const std::string& phase) const {
        auto it = phases_.find(phase);
        return it == phases_.end() ? 0 : it->second.over;
    }

private:
    struct Phase {
        double worst = 0;
        int over = 0, ticks = 0;
    };
    QTimer timer_;
    double interval_;
    double last_ = 0;
    std::string phase_;
    std::map<std::string, Phase> phases_;
};

// Frame durations of a viewport, as VtkViewport measures them (draw and blit).
class FrameTimes : public QObject {
public:
    explicit FrameTimes(VtkViewport* view) {
        connect(view, &VtkViewport::frameRendered, this, [this, view] { times_.push_back(view->lastFrameMs()); });
    }
    void reset() { times_.clear(); }
    std::size_t count() const { return times_.size(); }
    double worst() const { return times_.empty() ? 0 : *std::max_element(times_.begin(), times_.end()); }
    double median() const {
        if (times_.empty()) return 0;
        std::vector<double> t = times_;
        std::nth_element(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(t.size() / 2), t.end());
        return t[t.size() / 2];
    }

private:
    std::vector<double> times_;
};

void row(const char* what, double value, const char* unit, double target, bool higherIsBetter) {
    const double ratio = value / target;
    const bool met = higherIsBetter ? ratio >= 1 : ratio <= 1;
    std::printf("  %-52s %12.1f %-6s ratio to %g: %6.2f %s\n", what, value, unit, target, ratio, met ? "(meets)" : "(misses)");
}

// Runs the event loop until `done` or `timeoutMs` (returns false on the timeout).
bool waitFor(const std::function<bool()>& done, double timeoutMs) {
    QEventLoop loop;
    QTimer poll;
    const double t0 = nowMs();
    bool ok = false;
    QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
        if (done()) ok = true, loop.quit();
        else if (nowMs() - t0 > timeoutMs) loop.quit();
    });
    poll.start(20);
    loop.exec();
    return ok;
}

void session(int artifacts, double speed, StallProbe& probe) {
    QTemporaryDir dir;
    MainWindowOptions o;
    o.workFolder = dir.filePath(QStringLiteral("work"));
    o.catalogue = dir.filePath(QStringLiteral("bench.lithocat"));
    o.demo = true;
    o.demoArtifacts = artifacts;
    MainWindow w(o);
    ScanSettings s = w.scan().settings();
    s.demoSpeed = speed;
    w.scan().setSettings(s);
    w.resize(1400, 860);
    w.show();
    VtkViewport* view = w.page(MainWindow::ScanStep)->findChild<VtkViewport*>(QStringLiteral("scanViewport"));
    FrameTimes frames(view);
    std::printf("session: %d tools on the demo board, simulator at %gx a real gantry\n", artifacts, speed);

    ScanController& scan = w.scan();
    double scanStart = 0, scanEnd = 0;
    QObject::connect(&scan, &ScanController::stateChanged, &w, [&](ScanController::State st) {
        if (st == ScanController::State::Scanning && scanStart == 0 && !scan.sessionFolder().isEmpty()) {
            scanStart = nowMs();
            frames.reset();
            probe.setPhase("scan");
        }
        if (st == ScanController::State::Done && scanStart > 0 && scanEnd == 0) {
            scanEnd = nowMs();
            probe.setPhase("grouping");
        }
    });
    if (!waitFor([&] { return scanEnd > 0; }, 1800e3)) {
        std::printf("  the scan did not finish (state %s)\n", qPrintable(ScanController::stateName(scan.state())));
        return;
    }
    const std::size_t scanFrames = frames.count();
    const std::size_t scanBudget = view->pointBudget(), scanDrawn = view->pointsDrawnLastFrame();
    const double scanFrameWorst = frames.worst(), scanFrameMedian = frames.median();
    const double seconds = (scanEnd - scanStart) / 1000;
    if (!waitFor([&] { return w.currentPage() == MainWindow::GroupingStep && w.grouping().rowCount() > 0; }, 1800e3)) {
        std::printf("  the grouping did not load\n");
        return;
    }
    w.findChild<QLineEdit*>(QStringLiteral("numberingPattern"))->setText(QStringLiteral("B-{n:03}"));
    w.findChild<QPushButton*>(QStringLiteral("numberGroups"))->click();
    probe.setPhase("processing");
    const double procStart = nowMs();
    w.findChild<QPushButton*>(QStringLiteral("confirmGroups"))->click();
    waitFor([&] { return w.processing().running(); }, 10e3);
    waitFor([&] { return !w.processing().running(); }, 3600e3);
    const double procSeconds = (nowMs() - procStart) / 1000;
    probe.setPhase("");

    std::printf("  scan: %zu points in %.1f s (%zu frames of the scan viewport, median %.1f ms, longest %.1f ms; "
                "point budget at the end %zu, %zu drawn)\n",
                scan.pointsTaken(), seconds, scanFrames, scanFrameMedian, scanFrameWorst, scanBudget, scanDrawn);
    row("points per second into the viewport (scan)", static_cast<double>(scan.pointsTaken()) / seconds, "pts/s", kPointsTarget, true);
    row("longest UI stall while scanning", probe.worst("scan"), "ms", kStallTargetMs, false);
    std::printf("  %-52s %12d\n", "  timer ticks later than 50 ms while scanning", probe.over("scan"));
    row("longest UI stall while grouping loads", probe.worst("grouping"), "ms", kStallTargetMs, false);
    std::printf("  processing: %d artifacts in %.1f s\n", w.processing().rowCount(), procSeconds);
    row("longest UI stall while processing", probe.worst("processing"), "ms", kStallTargetMs, false);
    std::printf("  %-52s %12d\n", "  timer ticks later than 50 ms while processing", probe.over("processing"));
}

// A unit sphere subdivided until it has at least `triangles` faces (20 * 4^k), radius 30 mm.
void sphere(std::size_t triangles, std::vector<float>& xyz, std::vector<std::uint32_t>& tris) {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    xyz = {-1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, t, 0, -1, t, 0, 1, -t, 0, -1, -t, 0, 1};
    tris = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
            3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    while (tris.size() / 3 < triangles) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
        auto middle = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            auto [it, fresh] = mid.try_emplace({key.first, key.second}, static_cast<std::uint32_t>(xyz.size() / 3));
            if (fresh)
                for (int c = 0; c < 3; ++c) xyz.push_back((xyz[3 * a + static_cast<std::uint32_t>(c)] + xyz[3 * b + static_cast<std::uint32_t>(c)]) / 2);
            return it->second;
        };
        std::vector<std::uint32_t> next;
        next.reserve(tris.size() * 4);
        for (std::size_t f = 0; f < tris.size(); f += 3) {
            const std::uint32_t a = tris[f], b = tris[f + 1], c = tris[f + 2];
            const std::uint32_t ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
            next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        tris.swap(next);
    }
    for (std::size_t i = 0; i < xyz.size(); i += 3) {
        const float n = std::sqrt(xyz[i] * xyz[i] + xyz[i + 1] * xyz[i + 1] + xyz[i + 2] * xyz[i + 2]);
        for (int c = 0; c < 3; ++c) xyz[i + static_cast<std::size_t>(c)] *= 30.0f / n;
    }
}

// Renders `n` frames at rest, going round the standard views; returns the median and the
// longest grab() time (a grab renders at once).
std::pair<double, double> framesAtRest(VtkViewport& view, int n) {
    std::vector<double> t;
    constexpr StandardView views[] = {StandardView::Top, StandardView::Front, StandardView::Left, StandardView::Back, StandardView::Right};
    for (int i = 0; i < n; ++i) {
        view.setStandardView(views[i % 5]);
        const double t0 = nowMs();
        view.grab();
        t.push_back(nowMs() - t0);
    }
    std::sort(t.begin(), t.end());
    return {t[t.size() / 2], t.back()};
}

void stream(std::size_t total, StallProbe& probe) {
    VtkViewport view;
    view.resize(1000, 700);
    view.show();
    FrameTimes frames(&view);
    std::array<std::unique_ptr<PointStreamActor>, 4> heads;
    for (auto& h : heads) {
        h = std::make_unique<PointStreamActor>();
        h->setDisplayBudget(1'500'000);  // as the scan page
        view.add(*h);
    }
    view.resetCamera({0, 1000, 0, 500, 0, 60});
    waitFor([] { return true; }, 100);

    // Blocks of a board: rows of points in y, heights in z, each head its own strip.
    constexpr std::size_t kBlock = 10'000;
    std::vector<float> block(3 * kBlock);
    std::size_t fed = 0;
    std::printf("stream: %zu points into 4 PointStreamActors (budget 1.5 M each) in blocks of %zu\n", total, kBlock);
    probe.setPhase("stream");
    const double t0 = nowMs();
    QTimer feeder;
    QObject::connect(&feeder, &QTimer::timeout, &view, [&] {
        for (std::size_t h = 0; h < 4 && fed < total; ++h) {
            for (std::size_t i = 0; i < kBlock; ++i) {
                const std::size_t id = fed + i;
                block[3 * i] = static_cast<float>(id % 2000) * 0.5f;
                block[3 * i + 1] = static_cast<float>(id / 2000 % 1000) * 0.5f;
                block[3 * i + 2] = 10.0f + 10.0f * std::sin(static_cast<float>(id % 2000) * 0.01f);
            }
            heads[h]->append(block, static_cast<Head>(h));
            fed += kBlock;
        }
        view.render();
    });
    feeder.start(0);
    waitFor([&] { return fed >= total; }, 3600e3);
    feeder.stop();
    const double seconds = (nowMs() - t0) / 1000;
    probe.setPhase("");
    std::printf("  %zu frames while streaming, median %.1f ms, longest %.1f ms\n", frames.count(), frames.median(), frames.worst());
    row("points per second taken in (append + render)", static_cast<double>(fed) / seconds, "pts/s", kPointsTarget, true);
    row("longest UI stall while streaming", probe.worst("stream"), "ms", kStallTargetMs, false);

    std::size_t drawn = 0;
    for (auto& h : heads) drawn += h->drawnCount();
    const auto [median, worst] = framesAtRest(view, 10);
    std::printf("  at rest: %zu points, %zu drawn\n", fed, drawn);
    row("frame at rest with the points (median)", median, "ms", kStallTargetMs, false);
    row("frame at rest with the points (longest)", worst, "ms", kStallTargetMs, false);
    for (auto& h : heads) view.remove(*h);
}

void mesh(std::size_t triangles) {
    std::vector<float> xyz;
    std::vector<std::uint32_t> tris;
    sphere(triangles, xyz, tris);
    std::vector<std::int32_t> labels(tris.size() / 3);
    for (std::size_t f = 0; f < labels.size(); ++f) labels[f] = static_cast<std::int32_t>(f / 50000 % 7);
    VtkViewport view;
    view.resize(1000, 700);
    view.show();
    waitFor([] { return true; }, 100);
    MeshActor actor;
    double t0 = nowMs();
    actor.setMesh(xyz, tris, labels);
    const double setMs = nowMs() - t0;
    view.add(actor);
    view.resetCamera();
    t0 = nowMs();
    view.grab();
    const double firstMs = nowMs() - t0;
    std::printf("mesh: a sphere of %zu triangles, %zu vertices\n", tris.size() / 3, xyz.size() / 3);
    std::printf("  %-52s %12.1f ms\n", "MeshActor::setMesh", setMs);
    row("first frame (upload)", firstMs, "ms", kStallTargetMs, false);
    const auto [median, worst] = framesAtRest(view, 10);
    row("frame at rest with the mesh (median)", median, "ms", kStallTargetMs, false);
    row("frame at rest with the mesh (longest)", worst, "ms", kStallTargetMs, false);
    const QPoint centre(view.width() / 2, view.height() / 2);
    t0 = nowMs();
    const bool hit = view.pickFace(centre).has_value();
    const double pickMs = nowMs() - t0;
    row("first pickFace", pickMs, "ms", kStallTargetMs, false);
    t0 = nowMs();
    view.pickFace(centre + QPoint(10, 10));
    row("later pickFace", nowMs() - t0, "ms", kStallTargetMs, false);
    if (!hit) std::printf("  (the pick missed the sphere)\n");
    // Recolouring a whole mesh (an annotation set loaded) and the frame after it.
    for (auto& l : labels) l = (l + 1) % 7;
    t0 = nowMs();
    actor.setFaceLabels(labels, {});
    view.grab();
    row("relabel every face + frame", nowMs() - t0, "ms", kStallTargetMs, false);
    view.remove(actor);
}

}  // namespace

int main(int argc, char** argv) {
    int artifacts = 24;
    double speed = 10000;
    std::size_t points = 10'000'000, triangles = 1'000'000;
    bool withSession = true, trace = false;
    for (int i = 1; i < argc; ++i) {
        const bool hasValue = i + 1 < argc;
        if (hasValue && !std::strcmp(argv[i], "--artifacts")) artifacts = std::atoi(argv[++i]);
        else if (hasValue && !std::strcmp(argv[i], "--speed")) speed = std::atof(argv[++i]);
        else if (hasValue && !std::strcmp(argv[i], "--points")) points = std::strtoull(argv[++i], nullptr, 10);
        else if (hasValue && !std::strcmp(argv[i], "--triangles")) triangles = std::strtoull(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--no-session")) withSession = false;
        else if (!std::strcmp(argv[i], "--trace")) trace = true;
        else {
            std::fprintf(stderr, "usage: bench_viewport [--artifacts N (24)] [--speed S (10000)] [--points P (10000000)] "
                                 "[--triangles T (1000000)] [--no-session] [--trace]\n");
            return std::strcmp(argv[i], "--help") == 0 ? 0 : 2;
        }
    }
    // VTK 9.1 needs GLX (DESIGN.md section 4): without a display, run again under Xvfb.
    if (std::getenv("DISPLAY") == nullptr || *std::getenv("DISPLAY") == '\0') {
        if (std::getenv("LITHOSCAN_BENCH_XVFB") != nullptr) {
            std::fprintf(stderr, "bench_viewport: still no DISPLAY under xvfb-run\n");
            return 1;
        }
        setenv("LITHOSCAN_BENCH_XVFB", "1", 1);
        std::vector<char*> args{const_cast<char*>("xvfb-run"), const_cast<char*>("-a"), const_cast<char*>("-s"),
                                const_cast<char*>("-screen 0 1600x1000x24")};
        args.insert(args.end(), argv, argv + argc);
        args.push_back(nullptr);
        std::fflush(stdout);
        execvp("xvfb-run", args.data());
        std::fprintf(stderr, "bench_viewport: no DISPLAY and xvfb-run cannot be run (%s): install xvfb\n", std::strerror(errno));
        return 0;
    }
    qputenv("QT_QPA_PLATFORM", qgetenv("QT_QPA_PLATFORM").isEmpty() ? QByteArray("xcb") : qgetenv("QT_QPA_PLATFORM"));
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    VtkViewport::setDefaultSurfaceFormat();
    TracingApplication app(argc, argv);
    app.tracing = trace;
    QApplication::setOrganizationName(QStringLiteral("LithoscanBench"));
    QApplication::setApplicationName(QStringLiteral("LithoscanBenchViewport"));
    QStandardPaths::setTestModeEnabled(true);
    std::printf("viewport benchmark (Xvfb, %s); targets: UI stall <= %g ms, >= %g points/s\n",
                std::getenv("LITHOSCAN_BENCH_XVFB") ? "started by the benchmark" : "DISPLAY given", kStallTargetMs, kPointsTarget);
    StallProbe probe;
    if (withSession) session(artifacts, speed, probe);
    stream(points, probe);
    mesh(triangles);
    app.print();
    return 0;
}
