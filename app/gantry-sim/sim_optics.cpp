#include "gantry-sim/sim_optics.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Dense>
#include <tbb/parallel_for.h>

namespace lithoscan::sim {
namespace {

std::uint64_t splitmix(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

double unit(std::uint64_t h) { return (static_cast<double>(h >> 11) + 0.5) * (1.0 / 9007199254740992.0); }

// Rasterises triangle (p0, p1, p2), given in grid coordinates (col, row, value), onto the
// integer grid [0, cols) x [0, rows); `keep(cell, value)` decides per covered cell centre.
template <class Keep>
void rasterise(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, std::int64_t cols,
               std::int64_t rows, Keep&& keep) {
    const double area = (p1.x() - p0.x()) * (p2.y() - p0.y()) - (p2.x() - p0.x()) * (p1.y() - p0.y());
    if (std::abs(area) < 1e-12) return;  // seen edge-on
    const double x0 = std::max(0.0, std::ceil(std::min({p0.x(), p1.x(), p2.x()})));
    const double x1 = std::min(static_cast<double>(cols - 1), std::floor(std::max({p0.x(), p1.x(), p2.x()})));
    const double y0 = std::max(0.0, std::ceil(std::min({p0.y(), p1.y(), p2.y()})));
    const double y1 = std::min(static_cast<double>(rows - 1), std::floor(std::max({p0.y(), p1.y(), p2.y()})));
    if (x0 > x1 || y0 > y1) return;
    const double inv = 1.0 / area;
    for (double y = y0; y <= y1; y += 1.0) {
        for (double x = x0; x <= x1; x += 1.0) {
            const double w0 = ((p1.x() - x) * (p2.y() - y) - (p2.x() - x) * (p1.y() - y)) * inv;
            const double w1 = ((p2.x() - x) * (p0.y() - y) - (p0.x() - x) * (p2.y() - y)) * inv;
            const double w2 = 1.0 - w0 - w1;
            if (w0 < 0 || w1 < 0 || w2 < 0) continue;
            keep(static_cast<std::int64_t>(y) * cols + static_cast<std::int64_t>(x), w0 * p0.z() + w1 * p1.z() + w2 * p2.z());
        }
    }
}

}  // namespace

double refractionOffset(const OpticsOptions& o, double incidence) {
    const double s = std::sin(incidence);
    return o.glassThickness * (1.0 - std::cos(incidence) / std::sqrt(o.refractiveIndex * o.refractiveIndex - s * s));
}

ProfileCaster::ProfileCaster(const IndexedMesh& scene, std::array<acq::HeadGeometry, 4> truth, OpticsOptions options,
                             double xMin, double xMax)
    : truth_(truth), opt_(options), xMin_(xMin), xMax_(xMax) {
    const auto& v = scene.vertices;
    tris_.reserve(scene.triangles.size());
    for (const auto& t : scene.triangles) {
        Tri r{v.position(t[0]).cast<double>(), v.position(t[1]).cast<double>(), v.position(t[2]).cast<double>(), 0, 0};
        r.yMin = static_cast<float>(std::min({r.a.y(), r.b.y(), r.c.y()}));
        r.yMax = static_cast<float>(std::max({r.a.y(), r.b.y(), r.c.y()}));
        tris_.push_back(r);
    }
    std::sort(tris_.begin(), tris_.end(), [](const Tri& a, const Tri& b) { return a.yMin < b.yMin; });
}

std::shared_ptr<const LineRaster> ProfileCaster::line(std::int32_t yUm, std::uint32_t pitchUm, std::uint16_t step) {
    {
        std::lock_guard lock(mutex_);
        for (const auto& l : cache_)
            if (l->yUm == yUm && l->pitchUm == pitchUm && l->step == step) return l;
    }
    auto line = std::make_shared<LineRaster>();
    line->yUm = yUm;
    line->pitchUm = pitchUm;
    line->step = step;
    line->points = acq::kNativePoints / step;
    const double pitch = pitchUm * 1e-3;
    line->kMin = static_cast<std::int64_t>(std::floor(xMin_ / pitch));
    line->rows = static_cast<std::int64_t>(std::ceil(xMax_ / pitch)) - line->kMin + 1;
    // Triangles that can matter: within the line's half width (plus the heads' offsets) of y.
    const double y = yUm * 1e-3, half = acq::kNativePoints * acq::kNativeSpacingUm * 1e-3 / 2 + 10.0;
    std::vector<const Tri*> band;
    for (const auto& t : tris_) {
        if (t.yMin > y + half) break;
        if (t.yMax >= y - half) band.push_back(&t);
    }
    const auto t0 = std::chrono::steady_clock::now();
    tbb::parallel_for(0, 4, [&](int h) { castHead(h, *line, band); });
    if (std::getenv("LITHOSCAN_SIM_VERBOSE"))
        std::fprintf(stderr, "optics: line y=%.3f mm, %zu triangles, %.3f s\n", y, band.size(),
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::lock_guard lock(mutex_);
    cache_.push_back(line);
    if (cache_.size() > 3) cache_.erase(cache_.begin());
    return line;
}

void ProfileCaster::castHead(int head, LineRaster& line, const std::vector<const Tri*>& band) const {
    const acq::HeadGeometry& g = truth_[static_cast<std::size_t>(head)];
    const double pitch = line.pitchUm * 1e-3, spacing = acq::kNativeSpacingUm * 1e-3 * line.step;
    const int n = line.points;
    const Eigen::Vector3d base = Eigen::Vector3d(line.kMin * pitch, line.yUm * 1e-3, 0) + g.origin;
    // p - base = k * pitch * ex + u * lateral + r * laser
    Eigen::Matrix3d M;
    M.col(0) = Eigen::Vector3d(pitch, 0, 0);
    M.col(1) = g.lateral;
    M.col(2) = g.laser;
    const Eigen::Matrix3d Minv = M.inverse();
    const double iCentre = (n - 1) * 0.5;
    auto toGrid = [&](const Eigen::Vector3d& p) {
        Eigen::Vector3d q = Minv * (p - base);  // (k, u, r)
        return Eigen::Vector3d(q.y() / spacing + iCentre, q.x(), q.z());  // (col i, row k, range)
    };
    const std::int64_t cells = line.rows * n;
    std::vector<float> range(static_cast<std::size_t>(cells), std::numeric_limits<float>::infinity());
    std::vector<const Tri*> hit(static_cast<std::size_t>(cells), nullptr);
    for (const Tri* t : band)
        rasterise(toGrid(t->a), toGrid(t->b), toGrid(t->c), n, line.rows, [&](std::int64_t c, double r) {
            const auto i = static_cast<std::size_t>(c);
            if (r > 0 && r < range[i]) {
                range[i] = static_cast<float>(r);
                hit[i] = t;
            }
        });

    // Shadow map along the camera direction: depth = dot(p, camera), larger is nearer.
    const Eigen::Vector3d cam = g.camera.normalized();
    const Eigen::Vector3d e2 = (g.lateral - g.lateral.dot(cam) * cam).normalized();
    const Eigen::Vector3d e1 = e2.cross(cam);
    const double cell = opt_.cameraCell;
    // Extent of the map: every laser hit of this line and its possible occluders.
    double aMin = 1e30, aMax = -1e30, bMin = 1e30, bMax = -1e30;
    for (const Tri* t : band)
        for (const Eigen::Vector3d* p : {&t->a, &t->b, &t->c}) {
            aMin = std::min(aMin, p->dot(e1)); aMax = std::max(aMax, p->dot(e1));
            bMin = std::min(bMin, p->dot(e2)); bMax = std::max(bMax, p->dot(e2));
        }
    std::vector<float> depth;
    std::int64_t cols = 0, rows = 0;
    if (!band.empty()) {
        cols = static_cast<std::int64_t>((aMax - aMin) / cell) + 2;
        rows = static_cast<std::int64_t>((bMax - bMin) / cell) + 2;
        depth.assign(static_cast<std::size_t>(cols * rows), -std::numeric_limits<float>::infinity());
        auto toMap = [&](const Eigen::Vector3d& p) {
            return Eigen::Vector3d((p.dot(e1) - aMin) / cell, (p.dot(e2) - bMin) / cell, p.dot(cam));
        };
        for (const Tri* t : band)
            rasterise(toMap(t->a), toMap(t->b), toMap(t->c), cols, rows, [&](std::int64_t c, double d) {
                if (d > depth[static_cast<std::size_t>(c)]) depth[static_cast<std::size_t>(c)] = static_cast<float>(d);
            });
    }
    auto seenByCamera = [&](const Eigen::Vector3d& p) {
        if (depth.empty()) return true;
        const auto a = static_cast<std::int64_t>(std::lround((p.dot(e1) - aMin) / cell));
        const auto b = static_cast<std::int64_t>(std::lround((p.dot(e2) - bMin) / cell));
        if (a < 0 || b < 0 || a >= cols || b >= rows) return true;
        return p.dot(cam) >= depth[static_cast<std::size_t>(b * cols + a)] - opt_.cameraBias;
    };

    const bool underGlass = head >= 2;
    const double incidence = std::acos(std::min(1.0, std::abs(g.laser.z())));
    const double glass = underGlass ? refractionOffset(opt_, incidence) : 0.0;
    auto& out = line.ranges[static_cast<std::size_t>(head)];
    out.assign(static_cast<std::size_t>(cells), 0);
    for (std::int64_t k = 0; k < line.rows; ++k) {
        const std::int64_t kk = line.kMin + k;
        for (int i = 0; i < n; ++i) {
            const float r = range[static_cast<std::size_t>(k * n + i)];
            if (!std::isfinite(r)) continue;
            // The lit face must face both the laser and the camera (a face turned away from the
            // camera is never seen, however small the shadow map's bias), and nothing may stand
            // between it and the camera.
            const Tri* t = hit[static_cast<std::size_t>(k * n + i)];
            const Eigen::Vector3d normal = (t->b - t->a).cross(t->c - t->a);
            if (normal.dot(g.laser) >= 0 || normal.dot(cam) <= 0) continue;
            const Eigen::Vector3d p = base + Eigen::Vector3d(k * pitch, 0, 0) + ((i - iCentre) * spacing) * g.lateral + double(r) * g.laser;
            if (!seenByCamera(p)) continue;
            // Deterministic noise: the same place always measures the same.
            std::uint64_t h = splitmix(opt_.seed ^ (static_cast<std::uint64_t>(head) << 60));
            h = splitmix(h ^ static_cast<std::uint64_t>(kk * static_cast<std::int64_t>(line.pitchUm)));
            h = splitmix(h ^ static_cast<std::uint64_t>(static_cast<std::int64_t>(line.yUm)));
            h = splitmix(h ^ static_cast<std::uint64_t>(i * line.step));
            if (unit(h) < opt_.dropout) continue;
            const double u1 = unit(splitmix(h + 1)), u2 = unit(splitmix(h + 2));
            const double noise = opt_.noiseSigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
            const double measured = r + noise - glass;
            if (measured < acq::kRangeMin || measured > acq::kRangeMax) continue;
            out[static_cast<std::size_t>(k * n + i)] =
                static_cast<std::uint16_t>(std::clamp<long>(std::lround(measured / acq::kRangeUnit), 1, 65535));
        }
    }
}

}  // namespace lithoscan::sim
