#include "repair/hole_detection.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace lithoscan::repair {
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

namespace {

std::uint32_t lowbias32(std::uint32_t x) {  // C. Wellons: a bijection that mixes all bits
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    return x ^ (x >> 16);
}

// The border pass with sums of `Sum` bits (std::uint16_t or std::uint32_t) of the top bits
// of lowbias32: the vertices whose sum is not zero, ascending.
template <class Sum>
std::vector<std::uint32_t> unclosedFans(const IndexedMesh& mesh, std::vector<Sum>& sum) {
    constexpr int kShift = 32 - 8 * static_cast<int>(sizeof(Sum));
    const std::size_t nv = mesh.vertices.size();
    sum.assign(nv, 0);
    auto hash = [](std::uint32_t v) { return static_cast<Sum>(lowbias32(v) >> kShift); };
    for (const Triangle& t : mesh.triangles) {
        const Sum h0 = hash(t[0]), h1 = hash(t[1]), h2 = hash(t[2]);
        sum[t[0]] = static_cast<Sum>(sum[t[0]] + h1 - h2);
        sum[t[1]] = static_cast<Sum>(sum[t[1]] + h2 - h0);
        sum[t[2]] = static_cast<Sum>(sum[t[2]] + h0 - h1);
    }
    std::vector<std::uint32_t> out;
    for (std::size_t v = 0; v < nv; ++v)
        if (sum[v] != 0) out.push_back(static_cast<std::uint32_t>(v));
    return out;
}

// The faces of the listed vertices (flag[v] != 0 exactly for them), in CSR form.
template <class Flag>
VertexFaces listFaces(const IndexedMesh& mesh, std::vector<std::uint32_t> vertices, const std::vector<Flag>& flag) {
    VertexFaces vf;
    vf.sparse = true;
    vf.vertex = std::move(vertices);
    auto place = [&](std::uint32_t v) {
        return static_cast<std::size_t>(std::lower_bound(vf.vertex.begin(), vf.vertex.end(), v) - vf.vertex.begin());
    };
    vf.start.assign(vf.vertex.size() + 1, 0);
    // Faces at a listed vertex, ascending: found in parallel blocks of faces (the pass reads
    // every face of the mesh; on a large mesh with small holes it is half of the serial part
    // of hole filling), joined in order.
    const std::size_t nf = mesh.triangles.size(), block = 65536;
    std::vector<std::vector<std::uint32_t>> parts((nf + block - 1) / block);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, parts.size(), 1), [&](const auto& r) {
        for (std::size_t b = r.begin(); b != r.end(); ++b)
            for (std::size_t f = b * block, end = std::min(nf, (b + 1) * block); f < end; ++f) {
                const Triangle& t = mesh.triangles[f];
                if ((flag[t[0]] | flag[t[1]] | flag[t[2]]) != 0) parts[b].push_back(static_cast<std::uint32_t>(f));
            }
    });
    std::vector<std::uint32_t> near;
    for (const auto& p : parts) near.insert(near.end(), p.begin(), p.end());
    for (std::uint32_t f : near)
        for (std::uint32_t v : mesh.triangles[f])
            if (flag[v]) ++vf.start[place(v) + 1];
    for (std::size_t i = 0; i < vf.vertex.size(); ++i) vf.start[i + 1] += vf.start[i];
    vf.face.resize(vf.start.back());
    std::vector<std::uint32_t> fill(vf.start.begin(), vf.start.end() - 1);
    for (std::uint32_t f : near)
        for (std::uint32_t v : mesh.triangles[f])
            if (flag[v]) vf.face[fill[place(v)]++] = f;
    return vf;
}

// Does every border edge of a listed vertex lead to a listed vertex? An edge u-w of a listed
// vertex u lies on a border when one face at u has it; w is then a border vertex too, and
// missing from the list only when its sum collided to zero.
template <class Flag>
bool bordersComplete(const IndexedMesh& mesh, const VertexFaces& vf, const std::vector<Flag>& flag) {
    std::vector<std::uint32_t> others;
    for (std::size_t i = 0; i < vf.vertex.size(); ++i) {
        const std::uint32_t u = vf.vertex[i];
        others.clear();
        for (std::uint32_t k = vf.start[i]; k < vf.start[i + 1]; ++k)
            for (std::uint32_t w : mesh.triangles[vf.face[k]])
                if (w != u && !flag[w]) others.push_back(w);
        std::sort(others.begin(), others.end());
        for (std::size_t a = 0; a < others.size();) {
            std::size_t b = a;
            while (b < others.size() && others[b] == others[a]) ++b;
            if (b - a == 1) return false;  // an edge with one face, to an unlisted vertex
            a = b;
        }
    }
    return true;
}

}  // namespace

VertexFaces borderVertexFaces(const IndexedMesh& mesh) {
    // One array the size of the mesh (the sums, then each vertex's flag) and passes over the
    // faces, nothing else of the mesh's size: on a large mesh with small holes this pass is
    // most of hole filling's fixed cost, and fresh memory costs a page fault per 4 KiB (in the
    // benchmark's forked child a copy-on-write fault, 20-40 us on this machine): 16-bit sums,
    // half the pages of 32-bit ones (217k vertices: 213 -> 107 pages).
    //
    // About a vertex with one gap in its fan the faces run in a chain, each face's "after"
    // neighbour being the next face's "before" one, so the sum is h(last after) - h(first
    // before) of the gap's two border neighbours: zero only when their 16-bit hashes collide
    // (probability 2^-16; with two or more gaps, the same). A border vertex missed so is seen
    // from its border neighbours, whose edge to it has one face; then the pass is done again
    // with 32-bit sums of a bijective hash (exact at one gap, 2^-32 with more).
    std::vector<std::uint16_t> sum16;
    std::vector<std::uint32_t> vertices = unclosedFans(mesh, sum16);
    VertexFaces vf = listFaces(mesh, vertices, sum16);
    if (bordersComplete(mesh, vf, sum16)) return vf;
    sum16 = {};
    std::vector<std::uint32_t> sum32;
    vertices = unclosedFans(mesh, sum32);
    return listFaces(mesh, std::move(vertices), sum32);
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

}  // namespace lithoscan::repair
