#include "processing/grouping.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "base/error.h"
#include "geometry/knn_index.h"

namespace lithoscan::proc {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Points sorted into grid columns (x, y) and, within a column, into cells by z.
struct Grid {
    double cell = 1, x0 = 0, y0 = 0, z0 = 0;
    std::int64_t nx = 0, ny = 0;
    std::vector<std::uint32_t> order;        // solid point indices, by column, then z cell, then index
    std::vector<std::uint32_t> columnCells;  // nx*ny + 1: first cell of each column
    std::vector<std::uint32_t> cellStart;    // cells + 1: first entry of `order` of each cell
    std::vector<std::int32_t> cellZ;

    std::int64_t ix(float x) const { return static_cast<std::int64_t>(std::floor((x - x0) / cell)); }
    std::int64_t iy(float y) const { return static_cast<std::int64_t>(std::floor((y - y0) / cell)); }
    std::int32_t iz(float z) const { return static_cast<std::int32_t>(std::floor((z - z0) / cell)); }
    std::size_t cells() const { return cellZ.size(); }
};

Grid buildGrid(const PointCloud& pc, const std::vector<std::uint8_t>& solid, double cell) {
    Grid g;
    g.cell = cell;
    Aabb box;
    for (std::size_t i = 0; i < pc.size(); ++i)
        if (solid[i]) box.extend(pc.position(i));
    if (box.empty()) {
        g.columnCells.assign(1, 0);
        g.cellStart.assign(1, 0);
        return g;
    }
    g.x0 = box.min.x();
    g.y0 = box.min.y();
    g.z0 = box.min.z();
    g.nx = static_cast<std::int64_t>((box.max.x() - box.min.x()) / cell) + 1;
    g.ny = static_cast<std::int64_t>((box.max.y() - box.min.y()) / cell) + 1;
    const auto columns = static_cast<std::size_t>(g.nx * g.ny);
    if (columns > (std::size_t{1} << 31)) throw InvalidArgument("grouping: the points span too large a region for the link distance");
    // Counting sort by column, stable in the point index.
    std::vector<std::uint32_t> count(columns + 1, 0);
    auto columnOf = [&](std::size_t i) {
        return static_cast<std::size_t>(g.ix(pc.xs()[i]) * g.ny + g.iy(pc.ys()[i]));
    };
    for (std::size_t i = 0; i < pc.size(); ++i)
        if (solid[i]) ++count[columnOf(i) + 1];
    std::partial_sum(count.begin(), count.end(), count.begin());
    g.order.resize(count.back());
    {
        std::vector<std::uint32_t> next(count.begin(), count.end() - 1);
        for (std::size_t i = 0; i < pc.size(); ++i)
            if (solid[i]) g.order[next[columnOf(i)]++] = static_cast<std::uint32_t>(i);
    }
    // Within each column: by z cell, then index; then the cells of each column.
    std::vector<std::uint32_t> cellsIn(columns + 1, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, columns, 1024), [&](const auto& r) {
        for (std::size_t c = r.begin(); c != r.end(); ++c) {
            auto b = g.order.begin() + count[c], e = g.order.begin() + count[c + 1];
            if (b == e) continue;
            std::sort(b, e, [&](std::uint32_t p, std::uint32_t q) {
                const auto zp = g.iz(pc.zs()[p]), zq = g.iz(pc.zs()[q]);
                return zp != zq ? zp < zq : p < q;
            });
            std::uint32_t n = 1;
            for (auto it = b + 1; it != e; ++it)
                if (g.iz(pc.zs()[*it]) != g.iz(pc.zs()[*(it - 1)])) ++n;
            cellsIn[c + 1] = n;
        }
    });
    std::partial_sum(cellsIn.begin(), cellsIn.end(), cellsIn.begin());
    g.columnCells = std::move(cellsIn);
    const std::size_t cells = g.columnCells.back();
    g.cellStart.resize(cells + 1);
    g.cellZ.resize(cells);
    g.cellStart[cells] = static_cast<std::uint32_t>(g.order.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, columns, 1024), [&](const auto& r) {
        for (std::size_t c = r.begin(); c != r.end(); ++c) {
            std::uint32_t k = g.columnCells[c];
            for (std::uint32_t j = count[c]; j < count[c + 1]; ++j) {
                const auto z = g.iz(pc.zs()[g.order[j]]);
                if (j == count[c] || z != g.cellZ[k - 1]) {
                    g.cellStart[k] = j;
                    g.cellZ[k] = z;
                    ++k;
                }
            }
        }
    });
    return g;
}

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t a) {
    while (parent[a] != a) {
        parent[a] = parent[parent[a]];
        a = parent[a];
    }
    return a;
}

double cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Area of the convex hull of cell centres (Andrew's monotone chain), in cells.
double hullArea(std::vector<Eigen::Vector2d> p) {
    if (p.size() < 3) return static_cast<double>(p.size());
    std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
    std::vector<Eigen::Vector2d> h(2 * p.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
        h[k++] = p[i];
    }
    for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross2(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
        h[k++] = p[i - 1];
    }
    h.resize(k - 1);
    double a = 0;
    for (std::size_t i = 0; i < h.size(); ++i) a += h[i].x() * h[(i + 1) % h.size()].y() - h[(i + 1) % h.size()].x() * h[i].y();
    // The hull of cell centres misses half a cell all round: add the perimeter's half cell.
    double perimeter = 0;
    for (std::size_t i = 0; i < h.size(); ++i) perimeter += (h[(i + 1) % h.size()] - h[i]).norm();
    return 0.5 * std::abs(a) + 0.5 * perimeter + 1.0;
}

// Footprint parts after erosion and the footprint's solidity (the touching test).
int footprintParts(const PointCloud& pc, Group& g, const GroupingOptions& o) {
    const double cell = o.neckCell;
    const int pad = 2;
    const auto nx = static_cast<int>((g.bounds.max.x() - g.bounds.min.x()) / cell) + 1 + 2 * pad;
    const auto ny = static_cast<int>((g.bounds.max.y() - g.bounds.min.y()) / cell) + 1 + 2 * pad;
    std::vector<std::uint8_t> occ(static_cast<std::size_t>(nx) * ny, 0);
    auto at = [&](int x, int y) -> std::uint8_t& { return occ[static_cast<std::size_t>(y) * nx + x]; };
    for (auto i : g.points) {
        const int x = static_cast<int>((pc.xs()[i] - g.bounds.min.x()) / cell) + pad;
        const int y = static_cast<int>((pc.ys()[i] - g.bounds.min.y()) / cell) + pad;
        at(x, y) = 1;
    }
    // Closing by one cell fills the sampling's pinholes.
    auto morph = [&](bool dilate) {
        std::vector<std::uint8_t> out(occ.size(), 0);
        for (int y = 1; y + 1 < ny; ++y)
            for (int x = 1; x + 1 < nx; ++x) {
                bool any = false, all = true;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const bool v = at(x + dx, y + dy) != 0;
                        any |= v;
                        all &= v;
                    }
                out[static_cast<std::size_t>(y) * nx + x] = dilate ? any : all;
            }
        occ.swap(out);
    };
    morph(true);
    morph(false);
    {
        std::vector<Eigen::Vector2d> filled;
        for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x)
                if (at(x, y)) filled.emplace_back(x, y);
        g.solidity = filled.empty() ? 1.0 : static_cast<double>(filled.size()) / hullArea(filled);
    }
    // Chessboard distance to the nearest empty cell (two-pass chamfer).
    const int big = nx + ny;
    std::vector<int> d(occ.size());
    for (std::size_t i = 0; i < occ.size(); ++i) d[i] = occ[i] ? big : 0;
    auto D = [&](int x, int y) -> int& { return d[static_cast<std::size_t>(y) * nx + x]; };
    for (int y = 1; y < ny; ++y)
        for (int x = 1; x + 1 < nx; ++x)
            if (D(x, y)) D(x, y) = std::min({D(x, y), D(x - 1, y) + 1, D(x - 1, y - 1) + 1, D(x, y - 1) + 1, D(x + 1, y - 1) + 1});
    for (int y = ny - 2; y >= 0; --y)
        for (int x = nx - 2; x >= 1; --x)
            if (D(x, y)) D(x, y) = std::min({D(x, y), D(x + 1, y) + 1, D(x + 1, y + 1) + 1, D(x, y + 1) + 1, D(x - 1, y + 1) + 1});
    const int r = std::max(1, static_cast<int>(std::lround(o.neckErosion / cell)));
    std::vector<int> label(occ.size(), -1);
    std::vector<std::size_t> sizes;
    std::size_t total = 0;
    std::vector<std::size_t> stack;
    for (std::size_t s = 0; s < occ.size(); ++s) {
        if (d[s] <= r || label[s] >= 0) continue;
        const int id = static_cast<int>(sizes.size());
        sizes.push_back(0);
        stack.assign(1, s);
        label[s] = id;
        while (!stack.empty()) {
            const std::size_t c = stack.back();
            stack.pop_back();
            ++sizes[static_cast<std::size_t>(id)];
            const int cx = static_cast<int>(c % nx), cy = static_cast<int>(c / nx);
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int x = cx + dx, y = cy + dy;
                    if (x < 0 || y < 0 || x >= nx || y >= ny) continue;
                    const std::size_t n = static_cast<std::size_t>(y) * nx + x;
                    if (d[n] > r && label[n] < 0) {
                        label[n] = id;
                        stack.push_back(n);
                    }
                }
        }
        total += sizes.back();
    }
    int parts = 0;
    for (auto sz : sizes)
        if (static_cast<double>(sz) >= o.neckMinFraction * static_cast<double>(total)) ++parts;
    return std::max(parts, 1);
}

double boxGap(const Aabb& a, const Aabb& b) {
    const Eigen::Vector3f d = (a.min - b.max).cwiseMax(b.min - a.max).cwiseMax(Eigen::Vector3f::Zero());
    return d.norm();
}

Aabb inflate(const Aabb& b, float by) {
    Aabb r = b;
    r.min.array() -= by;
    r.max.array() += by;
    return r;
}

}  // namespace

std::string Group::describeFlags() const {
    std::ostringstream s;
    s.precision(2);
    s << std::fixed;
    const char* sep = "";
    for (const auto& c : close) {
        s << sep << ((flags & kGroupSplit) ? "close to (part of?) group " : "close to group ") << c.group << " (" << c.gap << " mm)";
        sep = "; ";
    }
    if (flags & kGroupTouching)
        s << sep << "footprint " << (footprintParts >= 2 ? "has a neck (" + std::to_string(footprintParts) + " parts)" : "is not convex")
          << ", solidity " << solidity << ": two artifacts touching?";
    return s.str();
}

GroupingResult groupArtifacts(const PointCloud& pc, const GroupingOptions& o, const Progress& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!(o.linkDistance > 0)) throw InvalidArgument("grouping: the link distance must be positive");
    if (pc.size() >= kNone) throw InvalidArgument("grouping: too many points for 32-bit indices");
    GroupingResult res;
    res.inputPoints = pc.size();
    const std::size_t n = pc.size();
    const float band = static_cast<float>(o.glassBand);

    // 0 solid, 1 glass band, 2 below the glass
    std::vector<std::uint8_t> kind(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 16), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const float z = pc.zs()[i];
            kind[i] = z > band ? 0 : (z >= -band ? 1 : 2);
        }
    });
    std::vector<std::uint8_t> solid(n);
    for (std::size_t i = 0; i < n; ++i) solid[i] = kind[i] == 0;

    const double cell = o.linkDistance / std::sqrt(3.0) * (1 - 1e-9);
    Grid g = buildGrid(pc, solid, cell);
    solid = {};
    res.cells = g.cells();
    progress.throwIfCancelled();
    progress.report(0.3, "grouping: grid");

    const float link2 = static_cast<float>(o.linkDistance * o.linkDistance);
    auto linked = [&](std::uint32_t a, std::uint32_t b) {
        for (std::uint32_t i = g.cellStart[a]; i < g.cellStart[a + 1]; ++i) {
            const Eigen::Vector3f p = pc.position(g.order[i]);
            for (std::uint32_t j = g.cellStart[b]; j < g.cellStart[b + 1]; ++j)
                if ((pc.position(g.order[j]) - p).squaredNorm() < link2) return true;
        }
        return false;
    };
    const std::size_t cells = g.cells();
    std::vector<std::uint32_t> parent(cells);
    std::iota(parent.begin(), parent.end(), 0u);
    auto unite = [&](std::uint32_t a, std::uint32_t b) {
        a = find(parent, a);
        b = find(parent, b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    };
    // Cells up to two apart can hold linked points (cells are link / sqrt 3 wide).
    for (std::int64_t cx = 0; cx < g.nx; ++cx) {
        if ((cx & 255) == 0) progress.throwIfCancelled();
        for (std::int64_t cy = 0; cy < g.ny; ++cy) {
            const auto col = static_cast<std::size_t>(cx * g.ny + cy);
            for (std::uint32_t a = g.columnCells[col]; a < g.columnCells[col + 1]; ++a) {
                for (std::int64_t dx = 0; dx <= 2; ++dx)
                    for (std::int64_t dy = -2; dy <= 2; ++dy) {
                        if (dx == 0 && dy < 0) continue;
                        const std::int64_t x = cx + dx, y = cy + dy;
                        if (x >= g.nx || y < 0 || y >= g.ny) continue;
                        const auto c2 = static_cast<std::size_t>(x * g.ny + y);
                        for (std::uint32_t b = g.columnCells[c2]; b < g.columnCells[c2 + 1]; ++b) {
                            if (dx == 0 && dy == 0 && b <= a) continue;
                            if (std::abs(g.cellZ[b] - g.cellZ[a]) > 2) continue;
                            if (find(parent, a) == find(parent, b)) continue;
                            if (linked(a, b)) unite(a, b);
                        }
                    }
            }
        }
    }
    progress.report(0.6, "grouping: clusters");

    // Component of every solid point, then the glass-band points that touch a component.
    std::vector<std::uint32_t> comp(n, kNone);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cells, 4096), [&](const auto& r) {
        for (std::size_t c = r.begin(); c != r.end(); ++c) {
            std::uint32_t root = static_cast<std::uint32_t>(c);
            while (parent[root] != root) root = parent[root];
            for (std::uint32_t j = g.cellStart[c]; j < g.cellStart[c + 1]; ++j) comp[g.order[j]] = root;
        }
    });
    // Glass-band points under an artifact's footprint (where its points above cover the glass
    // all around them) are its contact patch; the others are glass. The footprint raster's cells
    // are linkDistance wide; a cell holding points of two groups belongs to neither.
    if (g.cells() > 0) {
        const double fc = o.linkDistance;
        const std::int64_t fx = static_cast<std::int64_t>(g.nx * g.cell / fc) + 3, fy = static_cast<std::int64_t>(g.ny * g.cell / fc) + 3;
        constexpr std::uint32_t kMixed = kNone - 1;
        std::vector<std::uint32_t> owner(static_cast<std::size_t>(fx * fy), kNone);
        auto fcell = [&](float x, float y) -> std::int64_t {
            const auto cx = static_cast<std::int64_t>(std::floor((x - g.x0) / fc)) + 1;
            const auto cy = static_cast<std::int64_t>(std::floor((y - g.y0) / fc)) + 1;
            if (cx < 1 || cy < 1 || cx >= fx - 1 || cy >= fy - 1) return -1;
            return cx * fy + cy;
        };
        for (std::size_t i = 0; i < n; ++i) {
            if (comp[i] == kNone) continue;
            const auto c = fcell(pc.xs()[i], pc.ys()[i]);
            if (c < 0) continue;
            auto& w = owner[static_cast<std::size_t>(c)];
            w = w == kNone ? comp[i] : (w == comp[i] ? w : kMixed);
        }
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 14), [&](const auto& r) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                if (kind[i] != 1) continue;
                const auto c = fcell(pc.xs()[i], pc.ys()[i]);
                if (c < 0) continue;
                const std::uint32_t w = owner[static_cast<std::size_t>(c)];
                if (w == kNone || w == kMixed) continue;
                bool inside = true;
                for (std::int64_t dx = -1; dx <= 1 && inside; ++dx)
                    for (std::int64_t dy = -1; dy <= 1; ++dy)
                        if (owner[static_cast<std::size_t>(c + dx * fy + dy)] != w) {
                            inside = false;
                            break;
                        }
                if (inside) comp[i] = w;
            }
        });
    }
    g = Grid{};
    parent = {};
    progress.throwIfCancelled();

    // Component sizes; small ones are stray.
    std::vector<std::uint32_t> size(cells, 0);
    for (std::size_t i = 0; i < n; ++i) {
        if (comp[i] != kNone) ++size[comp[i]];
        else if (kind[i] == 1) ++res.glassPoints;
        else if (kind[i] == 2) ++res.belowGlassPoints;
    }
    std::vector<std::uint32_t> groupOf(cells, kNone);
    std::vector<Group> groups;
    for (std::size_t c = 0; c < cells; ++c) {
        if (size[c] == 0) continue;
        if (size[c] < o.minPoints) {
            res.strayPoints += size[c];
            ++res.strayClusters;
            continue;
        }
        groupOf[c] = static_cast<std::uint32_t>(groups.size());
        groups.emplace_back();
        groups.back().points.reserve(size[c]);
    }
    size = {};
    for (std::size_t i = 0; i < n; ++i) {
        if (comp[i] == kNone) continue;
        const auto gi = groupOf[comp[i]];
        if (gi == kNone) continue;
        Group& gr = groups[gi];
        gr.points.push_back(static_cast<std::uint32_t>(i));
        gr.bounds.extend(pc.position(i));
        gr.centroid += pc.position(i).cast<double>();
    }
    comp = {};
    kind = {};
    for (auto& gr : groups) gr.centroid /= static_cast<double>(gr.points.size());
    std::sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) {
        return a.centroid.x() != b.centroid.x() ? a.centroid.x() < b.centroid.x() : a.centroid.y() < b.centroid.y();
    });
    for (std::size_t i = 0; i < groups.size(); ++i) groups[i].id = static_cast<int>(i);
    progress.report(0.8, "grouping: flags");

    // Close pairs: boxes first, then the nearest points.
    const auto gap = static_cast<float>(o.closeGap);
    for (std::size_t a = 0; a < groups.size(); ++a)
        for (std::size_t b = a + 1; b < groups.size(); ++b) {
            Aabb fa = groups[a].bounds, fb = groups[b].bounds;
            fa.min.z() = fa.max.z() = fb.min.z() = fb.max.z() = 0;
            if (boxGap(fa, fb) >= o.closeGap) continue;
            const Aabb ra = inflate(groups[a].bounds, gap), rb = inflate(groups[b].bounds, gap);
            // Distances on the board (x, y): "laid 2 mm apart" is about footprints.
            auto flat = [&](std::uint32_t i) { return Eigen::Vector3f(pc.xs()[i], pc.ys()[i], 0); };
            auto within = [](const Aabb& box, std::span<const float> xy) {
                return xy[0] >= box.min.x() && xy[0] <= box.max.x() && xy[1] >= box.min.y() && xy[1] <= box.max.y();
            };
            std::vector<Eigen::Vector3f> near;
            for (auto i : groups[b].points) {
                const float xy[2] = {pc.xs()[i], pc.ys()[i]};
                if (within(ra, xy)) near.push_back(flat(i));
            }
            if (near.empty()) continue;
            const KnnIndex index{std::span<const Eigen::Vector3f>(near)};
            float best = std::numeric_limits<float>::max();
            for (auto i : groups[a].points) {
                const float xy[2] = {pc.xs()[i], pc.ys()[i]};
                if (within(rb, xy)) best = std::min(best, index.nearestDistance(flat(i)));
            }
            if (best >= gap) continue;
            groups[a].close.push_back({static_cast<int>(b), best});
            groups[b].close.push_back({static_cast<int>(a), best});
            groups[a].flags |= kGroupClose;
            groups[b].flags |= kGroupClose;
            const double ratio = static_cast<double>(std::min(groups[a].points.size(), groups[b].points.size())) /
                                 static_cast<double>(std::max(groups[a].points.size(), groups[b].points.size()));
            if (ratio < o.splitFraction) {
                groups[a].flags |= kGroupSplit;
                groups[b].flags |= kGroupSplit;
            }
        }
    tbb::parallel_for(std::size_t{0}, groups.size(), [&](std::size_t i) {
        auto& gr = groups[i];
        std::sort(gr.close.begin(), gr.close.end(), [](const auto& p, const auto& q) {
            return p.gap != q.gap ? p.gap < q.gap : p.group < q.group;
        });
        gr.footprintParts = footprintParts(pc, gr, o);
        if (gr.footprintParts >= 2 || gr.solidity < o.minSolidity) gr.flags |= kGroupTouching;
    });
    res.groups = std::move(groups);
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    progress.report(1.0, "grouping");
    return res;
}

}  // namespace lithoscan::proc
