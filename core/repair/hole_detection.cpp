#include "repair/hole_detection.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace lithoscan {
namespace {

// The face of `around` that runs a -> b, or -1.
std::int64_t faceWith(const IndexedMesh& mesh, const VertexFaces& around, std::uint32_t a, std::uint32_t b) {
    for (std::uint32_t f : around.of(a)) {
        const Triangle& t = mesh.triangles[f];
        for (int k = 0; k < 3; ++k)
            if (t[k] == a && t[(k + 1) % 3] == b) return f;
    }
    return -1;
}

}  // namespace

VertexFaces vertexFaces(const IndexedMesh& mesh) {
    VertexFaces vf;
    const std::size_t n = mesh.vertices.size();
    vf.start.assign(n + 1, 0);
    for (const Triangle& t : mesh.triangles)
        for (std::uint32_t v : t) ++vf.start[v + 1];
    for (std::size_t v = 0; v < n; ++v) vf.start[v + 1] += vf.start[v];
    vf.face.resize(vf.start[n]);
    std::vector<std::uint32_t> fill(vf.start.begin(), vf.start.end() - 1);
    for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
        for (std::uint32_t v : mesh.triangles[f]) vf.face[fill[v]++] = f;
    return vf;
}

VertexFaces borderVertexFaces(const IndexedMesh& mesh) {
    const std::size_t nv = mesh.vertices.size(), nf = mesh.triangles.size(), block = 65536;
    const std::size_t blocks = (nf + block - 1) / block;
    auto hash = [](std::uint64_t x) {  // splitmix64's finaliser: a bijection that mixes all bits
        x += 0x9e3779b97f4a7c15ull;
        x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
        x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
        return x ^ (x >> 31);
    };
    // Per thread sums (wrapping addition commutes: the same sums whatever the split).
    tbb::enumerable_thread_specific<std::vector<std::uint64_t>> sums([nv] { return std::vector<std::uint64_t>(nv, 0); });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& r) {
        std::vector<std::uint64_t>& s = sums.local();
        for (std::size_t f = r.begin() * block, end = std::min(nf, r.end() * block); f < end; ++f) {
            const Triangle& t = mesh.triangles[f];
            const std::uint64_t h0 = hash(t[0]), h1 = hash(t[1]), h2 = hash(t[2]);
            s[t[0]] += h1 - h2;
            s[t[1]] += h2 - h0;
            s[t[2]] += h0 - h1;
        }
    });
    std::vector<std::uint8_t> border(nv, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 16384), [&](const auto& r) {
        for (std::size_t v = r.begin(); v != r.end(); ++v) {
            std::uint64_t total = 0;
            for (const auto& s : sums) total += s[v];
            border[v] = total != 0 ? 1 : 0;
        }
    });
    sums.clear();
    // The faces at those vertices, in ascending order (blocks found in parallel, joined in order).
    std::vector<std::vector<std::uint32_t>> parts(blocks);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& r) {
        for (std::size_t b = r.begin(); b != r.end(); ++b)
            for (std::size_t f = b * block, end = std::min(nf, (b + 1) * block); f < end; ++f) {
                const Triangle& t = mesh.triangles[f];
                if (border[t[0]] | border[t[1]] | border[t[2]]) parts[b].push_back(static_cast<std::uint32_t>(f));
            }
    });
    std::vector<std::uint32_t> near;
    for (const auto& p : parts) near.insert(near.end(), p.begin(), p.end());
    VertexFaces vf;
    vf.start.assign(nv + 1, 0);
    for (std::uint32_t f : near)
        for (std::uint32_t v : mesh.triangles[f])
            if (border[v]) ++vf.start[v + 1];
    for (std::size_t v = 0; v < nv; ++v) vf.start[v + 1] += vf.start[v];
    vf.face.resize(vf.start[nv]);
    std::vector<std::uint32_t> fill(vf.start.begin(), vf.start.end() - 1);
    for (std::uint32_t f : near)
        for (std::uint32_t v : mesh.triangles[f])
            if (border[v]) vf.face[fill[v]++] = f;
    return vf;
}

void measureLoop(std::span<const Eigen::Vector3f> p, Hole& h) {
    const std::size_t n = p.size();
    h.perimeter = 0;
    for (std::size_t i = 0; i < n; ++i) h.perimeter += (p[(i + 1) % n] - p[i]).norm();
    h.meanEdgeLength = n ? h.perimeter / static_cast<double>(n) : 0.0;
    double d2 = 0;
    if (n <= 4096) {
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = i + 1; j < n; ++j) d2 = std::max(d2, double((p[i] - p[j]).squaredNorm()));
    } else {
        std::size_t a = 0;
        for (int sweep = 0; sweep < 2; ++sweep) {
            std::size_t far = a;
            double best = -1;
            for (std::size_t i = 0; i < n; ++i) {
                const double d = (p[i] - p[a]).squaredNorm();
                if (d > best) best = d, far = i;
            }
            d2 = std::max(d2, best);
            a = far;
        }
    }
    h.diameter = std::sqrt(d2);
}

std::vector<Hole> findHoles(const IndexedMesh& mesh) { return findHoles(mesh, borderVertexFaces(mesh)); }

std::vector<Hole> findHoles(const IndexedMesh& mesh, const VertexFaces& around) {
    // Border half-edges: (b, a) for a face half-edge a -> b that no face runs the other way.
    // Each vertex a looks at its own faces only: a -> b has a twin when one of them runs
    // b -> a, that is, has b just before a. In parallel blocks of vertices, joined in order.
    const std::size_t nv = mesh.vertices.size(), block = 16384;
    std::vector<std::vector<std::uint64_t>> parts((nv + block - 1) / block);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, parts.size(), 1), [&](const auto& r) {
        std::vector<std::uint32_t> next, prev;
        for (std::size_t blk = r.begin(); blk != r.end(); ++blk)
            for (auto a = static_cast<std::uint32_t>(blk * block), end = static_cast<std::uint32_t>(std::min(nv, (blk + 1) * block));
                 a < end; ++a) {
                const auto faces = around.of(a);
                if (faces.empty()) continue;
                next.clear();
                prev.clear();
                for (std::size_t i = 0; i < faces.size(); ++i) {
                    if (i > 0 && faces[i] == faces[i - 1]) continue;  // a face with a twice: listed twice
                    const Triangle& t = mesh.triangles[faces[i]];
                    for (int k = 0; k < 3; ++k)
                        if (t[k] == a) {
                            next.push_back(t[(k + 1) % 3]);
                            prev.push_back(t[(k + 2) % 3]);
                        }
                }
                for (std::uint32_t b : next)
                    if (b != a && std::find(prev.begin(), prev.end(), b) == prev.end())
                        parts[blk].push_back((static_cast<std::uint64_t>(b) << 32) | a);
            }
    });
    std::vector<std::uint64_t> border;
    for (const auto& p : parts) border.insert(border.end(), p.begin(), p.end());
    std::sort(border.begin(), border.end());
    border.erase(std::unique(border.begin(), border.end()), border.end());
    auto isBorder = [&](std::uint32_t a, std::uint32_t b) {
        return std::binary_search(border.begin(), border.end(), (static_cast<std::uint64_t>(a) << 32) | b);
    };
    // The border half-edge that follows p -> q: turn about q through its faces.
    auto next = [&](std::uint32_t p, std::uint32_t q) -> std::int64_t {
        std::int64_t f = faceWith(mesh, around, q, p);
        const std::size_t guard = around.of(q).size();
        for (std::size_t step = 0; f >= 0 && step <= guard; ++step) {
            const Triangle& t = mesh.triangles[f];
            std::uint32_t x = 0;
            for (int k = 0; k < 3; ++k)
                if (t[k] == q) x = t[(k + 2) % 3];  // the face runs q -> p -> x
            const std::int64_t g = faceWith(mesh, around, q, x);
            if (g < 0) return isBorder(q, x) ? std::int64_t(x) : -1;
            f = g;
        }
        return -1;
    };
    std::vector<std::uint8_t> used(border.size(), 0);
    auto indexOf = [&](std::uint32_t a, std::uint32_t b) {
        return static_cast<std::size_t>(
            std::lower_bound(border.begin(), border.end(), (static_cast<std::uint64_t>(a) << 32) | b) - border.begin());
    };
    std::vector<Hole> holes;
    std::vector<Eigen::Vector3f> positions;
    for (std::size_t e = 0; e < border.size(); ++e) {
        if (used[e]) continue;
        const auto s0 = static_cast<std::uint32_t>(border[e] >> 32);
        const auto s1 = static_cast<std::uint32_t>(border[e] & 0xffffffffu);
        Hole h;
        h.loop.push_back(s0);
        used[e] = 1;
        std::uint32_t p = s0, q = s1;
        bool ok = true;
        while (q != s0) {
            if (h.loop.size() > border.size()) {
                ok = false;
                break;
            }
            h.loop.push_back(q);
            const std::int64_t w = next(p, q);
            if (w < 0) {
                ok = false;
                break;
            }
            const std::size_t i = indexOf(q, static_cast<std::uint32_t>(w));
            if (used[i]) {
                ok = false;
                break;
            }
            used[i] = 1;
            p = q;
            q = static_cast<std::uint32_t>(w);
        }
        if (!ok || h.loop.size() < 3) continue;
        positions.clear();
        for (std::uint32_t v : h.loop) positions.push_back(mesh.vertices.position(v));
        measureLoop(positions, h);
        holes.push_back(std::move(h));
    }
    return holes;
}

}  // namespace lithoscan
