#include "repair/hole_detection.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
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
    // One array the size of the mesh (the sums, then each border vertex's place in the table)
    // and passes over the faces, nothing else of the mesh's size: on a large mesh with small
    // holes this pass is most of hole filling's fixed cost, and fresh memory costs a page
    // fault per 4 KiB: 32-bit sums, half the pages of 64-bit ones (in the benchmark's fresh
    // child, 217k vertices: 435 faults and 7-9 ms without huge pages).
    //
    // Why 32 bits are enough: about a vertex with one gap in its fan the faces run in a chain,
    // each face's "after" neighbour being the next face's "before" one, so the sum is
    // h(last after) - h(first before), the two border neighbours: different vertices, and h is
    // a bijection, so the sum is never zero (exact). Only a vertex with two or more gaps (loops
    // touching at a vertex) can sum to zero, by a collision of probability 2^-32.
    const std::size_t nv = mesh.vertices.size(), nf = mesh.triangles.size();
    auto hash = [](std::uint32_t x) {  // lowbias32 (C. Wellons): a bijection that mixes all bits
        x ^= x >> 16;
        x *= 0x7feb352du;
        x ^= x >> 15;
        x *= 0x846ca68bu;
        return x ^ (x >> 16);
    };
    std::vector<std::uint32_t> sum(nv, 0);
    for (std::size_t f = 0; f < nf; ++f) {
        const Triangle& t = mesh.triangles[f];
        const std::uint32_t h0 = hash(t[0]), h1 = hash(t[1]), h2 = hash(t[2]);
        sum[t[0]] += h1 - h2;
        sum[t[1]] += h2 - h0;
        sum[t[2]] += h0 - h1;
    }
    VertexFaces vf;
    vf.sparse = true;
    for (std::size_t v = 0; v < nv; ++v)
        if (sum[v] != 0) vf.vertex.push_back(static_cast<std::uint32_t>(v));
    // sum[v] becomes 1 + v's place among the border vertices (0: not on a border; vertex
    // indices are 32-bit, so the places fit).
    for (std::size_t i = 0; i < vf.vertex.size(); ++i) sum[vf.vertex[i]] = static_cast<std::uint32_t>(i + 1);
    vf.start.assign(vf.vertex.size() + 1, 0);
    std::vector<std::uint32_t> near;  // faces at a border vertex, ascending
    for (std::size_t f = 0; f < nf; ++f) {
        const Triangle& t = mesh.triangles[f];
        const std::uint32_t s0 = sum[t[0]], s1 = sum[t[1]], s2 = sum[t[2]];
        if ((s0 | s1 | s2) == 0) continue;
        near.push_back(static_cast<std::uint32_t>(f));
        if (s0) ++vf.start[s0];
        if (s1) ++vf.start[s1];
        if (s2) ++vf.start[s2];
    }
    for (std::size_t i = 0; i < vf.vertex.size(); ++i) vf.start[i + 1] += vf.start[i];
    vf.face.resize(vf.start.back());
    std::vector<std::uint32_t> fill(vf.start.begin(), vf.start.end() - 1);
    for (std::uint32_t f : near)
        for (std::uint32_t v : mesh.triangles[f])
            if (const std::uint32_t s = sum[v]) vf.face[fill[s - 1]++] = f;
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
    // The vertices to look at: all of them, or those a sparse table lists.
    const std::size_t nv = around.sparse ? around.vertex.size() : mesh.vertices.size(), block = 16384;
    std::vector<std::vector<std::uint64_t>> parts((nv + block - 1) / block);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, parts.size(), 1), [&](const auto& r) {
        std::vector<std::uint32_t> next, prev;
        for (std::size_t blk = r.begin(); blk != r.end(); ++blk)
            for (std::size_t slot = blk * block, end = std::min(nv, (blk + 1) * block); slot < end; ++slot) {
                const std::uint32_t a = around.sparse ? around.vertex[slot] : static_cast<std::uint32_t>(slot);
                const std::span<const std::uint32_t> faces{around.face.data() + around.start[slot],
                                                           around.face.data() + around.start[slot + 1]};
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
