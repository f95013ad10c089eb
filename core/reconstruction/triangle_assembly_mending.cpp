// Mending the faces turned over where two layers meet (seed paper section IV, steps 8-9: the
// layers' borders are shared, and where they cross, a few faces of a gap patch or of one layer
// lie on the surface the wrong way round): an edge flip, or a corner taken out and the disc of
// faces around it triangulated again. Part of TriangleAssembly's gap pass (closeSmallLoops).
#include "reconstruction/triangle_assembly.h"

#include <algorithm>
#include <utility>

#include <Eigen/Geometry>

namespace lithoscan::recon {

std::size_t TriangleAssembly::turnOverUpsideDownFaces(std::span<const std::uint8_t> seam) {
    // A patch face that points away from the surface at all three corners (a gap whose sides
    // overlapped so that no patch fitted the right way up) is turned over by flipping one of
    // its edges: the quad it forms with the face across that edge is split along the other
    // diagonal, when that diagonal is no edge yet and neither new face is upside down. The
    // faces stay consistently oriented and manifold. Where no flip fits, a corner is dropped
    // (dropCornerOf).
    // Besides patch faces, faces on the seam: where the two layers overlap, a few faces of one
    // layer can lie on the other's the wrong way round, oriented by their neighbours but
    // facing into the tool. Found first, then mended one by one in order.
    // Patch faces are those from firstFaceOfPass_ on; the seam's are in its vertices' fans.
    std::vector<std::uint32_t> patchOrSeam;
    for (auto f = static_cast<std::uint32_t>(firstFaceOfPass_); f < faces_.size(); ++f)
        if (!isDead(f)) patchOrSeam.push_back(f);
    for (std::uint32_t v = 0; v < seam.size(); ++v)
        if (seam[v] != 0) patchOrSeam.insert(patchOrSeam.end(), vertexFaces_[v].begin(), vertexFaces_[v].end());
    std::sort(patchOrSeam.begin(), patchOrSeam.end());
    patchOrSeam.erase(std::unique(patchOrSeam.begin(), patchOrSeam.end()), patchOrSeam.end());
    std::vector<std::uint32_t> candidates;
    for (std::uint32_t f : patchOrSeam)
        if (upsideDown(faces_[f], f)) candidates.push_back(f);
    std::size_t turned = 0;
    std::vector<std::uint32_t> dead;  // faces of dropped corners, out of every fan already
    for (std::size_t next = 0; next < candidates.size(); ++next) {
        const std::uint32_t f = candidates[next];
        if (std::find(dead.begin(), dead.end(), f) != dead.end() || !upsideDown(faces_[f], f)) continue;
        for (int e = 0; e < 3; ++e) {
            const Triangle t = faces_[f];
            const std::uint32_t a = t[e], b = t[(e + 1) % 3], c = t[(e + 2) % 3];
            const std::int64_t gi = faceWith(b, a);
            if (gi < 0) continue;
            const auto g = static_cast<std::uint32_t>(gi);
            std::uint32_t d = 0;
            for (int k = 0; k < 3; ++k)
                if (faces_[g][k] == a) d = faces_[g][(k + 1) % 3];  // g runs b -> a -> d
            if (d == c || edgeFaces(c, d) > 0) continue;
            const Triangle nf = {c, a, d}, ng = {d, b, c};
            // Judged against the surface without the two faces being replaced.
            auto against = [&](const Triangle& x) {
                const Eigen::Vector3f n = faceNormal(x);
                int count = 0;
                for (std::uint32_t v : x) {
                    Eigen::Vector3f s = cornerNormal(v, f);
                    for (std::uint32_t h : vertexFaces_[v])
                        if (h == g) s -= faceNormal(faces_[g]);
                    count += n.dot(s) < 0.f ? 1 : 0;
                }
                return count;
            };
            if (against(nf) == 3 || against(ng) == 3) continue;
            faces_[f] = nf;
            faces_[g] = ng;
            auto drop = [&](std::uint32_t v, std::uint32_t face) { vertexFaces_.erase(v, face); };
            drop(a, g);
            drop(b, f);
            vertexFaces_.push(c, g);
            vertexFaces_.push(d, f);
            ++turned;
            break;
        }
        if (upsideDown(faces_[f], f) && dropCornerOf(f, dead)) ++counts_.cornersDropped;
    }
    if (!dead.empty()) {
        std::sort(dead.begin(), dead.end());
        removeFaces(dead);
        counts_.foldedFacesRemoved -= dead.size();  // replaced, not folded
    }
    return turned;
}

bool TriangleAssembly::dropCornerOf(std::uint32_t f, std::vector<std::uint32_t>& dead) {
    // No flip turns the face: one of its corners stands where the two layers' borders cross,
    // so that every face through it is folded one way or the other. Such a corner whose faces
    // form a closed disc (at most 16) is taken out of the surface (its point is left out of
    // the mesh, like a duplicate) and the polygon its faces leave is triangulated again. Where
    // no single corner will do (neighbours turned over as well), all three corners go.
    constexpr std::size_t kLargestFan = 16;
    Triangle corners = faces_[f];
    std::sort(corners.begin(), corners.end(), [&](std::uint32_t a, std::uint32_t b) {
        return std::pair(vertexFaces_[a].size(), a) < std::pair(vertexFaces_[b].size(), b);
    });
    std::vector<std::uint32_t> region;
    for (std::uint32_t v : corners) {
        region.assign(vertexFaces_[v].begin(), vertexFaces_[v].end());
        if (region.size() <= kLargestFan && replaceRegion(region, dead)) return true;
    }
    region.clear();
    for (std::uint32_t v : corners) region.insert(region.end(), vertexFaces_[v].begin(), vertexFaces_[v].end());
    std::sort(region.begin(), region.end());
    region.erase(std::unique(region.begin(), region.end()), region.end());
    return region.size() <= 3 * kLargestFan && replaceRegion(region, dead);
}

bool TriangleAssembly::replaceRegion(const std::vector<std::uint32_t>& region, std::vector<std::uint32_t>& dead) {
    // The region's border: the half-edges of its faces that no other face of it runs back,
    // each with a face outside running it back, in one simple loop (the region a closed disc).
    // The patch runs them as the region's faces did. The region is triangulated again by
    // closeLoop and kept only if no new face is turned over; its inner vertices leave the
    // mesh. The surface stays closed, manifold and consistent.
    if (region.size() < 3) return false;
    auto inRegion = [&](std::int64_t g) {
        return g >= 0 && std::find(region.begin(), region.end(), static_cast<std::uint32_t>(g)) != region.end();
    };
    std::vector<std::pair<std::uint32_t, std::uint32_t>> border;
    for (std::uint32_t g : region)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = faces_[g][k], b = faces_[g][(k + 1) % 3];
            const std::int64_t back = faceWith(b, a);
            if (inRegion(back)) continue;
            if (back < 0) return false;  // the region reaches the surface's own border
            border.emplace_back(a, b);
        }
    std::sort(border.begin(), border.end());
    if (border.size() < 3 || std::adjacent_find(border.begin(), border.end(), [](const auto& x, const auto& y) {
                                 return x.first == y.first;
                             }) != border.end())
        return false;  // pinched: a vertex twice on the border
    std::vector<std::uint32_t> loop;
    for (std::uint32_t x = border.front().first; loop.size() <= border.size();) {
        loop.push_back(x);
        const auto it = std::lower_bound(border.begin(), border.end(), std::pair(x, std::uint32_t{0}));
        if (it == border.end() || it->first != x) return false;
        x = it->second;
        if (x == loop.front()) break;
    }
    if (loop.size() != border.size()) return false;  // more than one loop: not a disc
    for (std::uint32_t g : region)
        for (std::uint32_t w : faces_[g]) vertexFaces_.erase(w, g);
    const std::size_t before = faces_.size();
    const Counts counted = counts_;  // a mend is no gap: the report's gap figures stay
    bool ok = closeLoop(loop);
    counts_.loopsClosed = counted.loopsClosed;
    counts_.loopsNotFitting = counted.loopsNotFitting;
    for (std::size_t g = before; ok && g < faces_.size(); ++g)
        ok = !upsideDown(faces_[g], static_cast<std::uint32_t>(g));
    if (ok) {
        dead.insert(dead.end(), region.begin(), region.end());
        return true;
    }
    while (faces_.size() > before) {
        for (std::uint32_t w : faces_.back()) vertexFaces_.pop(w);
        faces_.pop_back();
    }
    blockers_.clear();
    for (std::uint32_t g : region)
        for (std::uint32_t w : faces_[g]) vertexFaces_.push(w, g);
    return false;
}

}  // namespace lithoscan::recon
