// Step (6) of Gopi's method (seed paper section II): the final triangles from the Delaunay
// neighbour rings. A triangle (p, a, b) is proposed by p when a and b are consecutive in p's
// ring; one proposed by all three of its vertices is Gopi's consistent triangle and is taken.
// Where noise or near-cocircular samples make the rings disagree, triangles proposed by two
// vertices, then by one, are added greedily if they fit: each edge keeps at most two faces and
// no vertex gets two faces whose angular sectors overlap about its normal, so the surface stays
// manifold and unfolded, and a region without samples (no proposals) stays open.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"
#include "mesh/orientation.h"
#include "reconstruction/local_delaunay.h"
#include "reconstruction/vertex_fans.h"

namespace lithoscan::recon {

class TriangleAssembly {
public:
    // `points` must outlive the assembly. `frameNormals` are the unsigned normals about which
    // each vertex's sectors are measured.
    TriangleAssembly(std::span<const Eigen::Vector3f> points, std::vector<Eigen::Vector3f> frameNormals);

    // Proposals of one pass. `rings` are in the pass's own indices; toGlobal maps them to
    // point indices. `maxEdge[i]` (global) bounds the edges a one-vote triangle may have.
    // `shared[i]` (global, optional) marks points an earlier pass already surrounds; a
    // triangle of shared points only is left to that pass.
    void addPass(const LocalRings& rings, std::span<const std::uint32_t> toGlobal, std::span<const float> maxEdge,
                 std::span<const std::uint8_t> shared = {});

    // Sets the normal about which a vertex's sectors are measured in the coming pass.
    void setFrameNormal(std::uint32_t v, const Eigen::Vector3f& n) { frame_[v] = n; }
    const Eigen::Vector3f& frameNormal(std::uint32_t v) const { return frame_[v]; }

    // Vertices on an edge with a single face.
    std::vector<std::uint32_t> borderVertices() const;

    // Orients the faces consistently (removing faces that fold the surface), then closes the
    // gaps of at most maxEdges edges (the small gaps that ring disagreement leaves, not the
    // regions the scanner never saw; 0 closes none). Returns how many gaps it closed.
    // A gap with a vertex marked in `seam` (the border points two layers share) may have up
    // to seamMaxEdges edges: there the layers' borders run side by side along the margin and
    // leave long, narrow gaps that are no unscanned region. A gap is closed by a minimum-area
    // patch that avoids faces turned over (pointing away from the surface at all three
    // corners) and faces folded onto a neighbour; where only such a patch fits, the faces on
    // its edges are taken to overlap the gap and go, and the larger gap is tried again. Patch
    // faces still turned over at the end are turned by an edge flip where one fits. Those
    // guards apply with a seam only (layers); without, gaps are closed by area and folds.
    std::size_t closeSmallLoops(std::size_t maxEdges, std::size_t seamMaxEdges = 0,
                                std::span<const std::uint8_t> seam = {});

    // Gaps longer than closeSmallLoops' maxEdges, up to `edges`, are closed too where they are
    // narrow (area / perimeter at most kNarrowWidth edge lengths): the strips of faces that
    // irregular samples' rings disagree on and the voids between random samples, not
    // unscanned regions.
    void setNarrowGapLimit(std::size_t edges) noexcept { narrowMaxEdges_ = edges; }
    static constexpr double kNarrowWidth = 1.0;

    std::size_t triangleCount() const noexcept { return faces_.size() - deadFaces_; }
    // Faces as unordered triples until closeSmallLoops, consistently oriented after it.
    std::vector<Triangle> takeTriangles() {
        compactFaces();
        return std::move(faces_);
    }

    struct Counts {
        std::size_t proposed = 0, byThree = 0, byTwo = 0, byOne = 0, rejected = 0;
        std::size_t foldedFacesRemoved = 0;
        std::size_t loopsClosed = 0, loopsTooLong = 0, loopsNotSimple = 0, loopsNotFitting = 0;
        std::size_t facesTurned = 0;  // patch faces turned the right way up by an edge flip
        std::size_t cornersDropped = 0;  // corners taken out where no flip turned a patch face
        std::size_t flapsRemoved = 0;    // faces meeting the surface at their corners only
    };
    const Counts& counts() const noexcept { return counts_; }

private:
    bool fits(const Triangle& t, bool checkSectors = true) const;
    bool sectorFree(std::uint32_t p, std::uint32_t a, std::uint32_t b) const;
    std::size_t edgeFaces(std::uint32_t a, std::uint32_t b) const;
    // Faces removed are marked dead and leave their corners' fans, which is all a gap's rounds
    // need (a face's id stays its id until the next compaction); compactFaces drops them from
    // faces_ and renames the rest, once for the whole pass over the surface rather than once
    // for each handful of faces removed.
    void removeFaces(const std::vector<std::uint32_t>& faces);
    void compactFaces();
    bool isDead(std::uint32_t f) const noexcept { return faces_[f][0] == kDeadFace; }
    static constexpr std::uint32_t kDeadFace = UINT32_MAX;
    // Faces of the islands to drop, from the parts of makeOrientationConsistent.
    std::vector<std::uint32_t> tinyComponents(const std::vector<std::uint32_t>& part, std::size_t parts) const;
    std::vector<std::uint32_t> tinyComponentsByVertices(std::size_t islandFaces) const;
    // Faces that are a part of their own (no face joined across an edge), from the same.
    static std::vector<std::uint32_t> facesAlone(const std::vector<std::uint32_t>& part, std::size_t parts);
    std::vector<std::uint32_t> acrossEdges() const;  // as makeOrientationConsistent takes them
    // removeFaces, and `border` (the gaps' half-edges, sorted) brought up to date.
    void removeFacesOnBorder(const std::vector<std::uint32_t>& faces,
                             std::vector<std::pair<std::uint32_t, std::uint32_t>>& border);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> borderHalfEdgesAround(
        const std::vector<std::uint32_t>& vertices) const;  // faces consistent
    std::size_t closeGaps(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& gapEdges, std::size_t maxEdges,
                          std::size_t seamMaxEdges, std::span<const std::uint8_t> seam);
    bool closeLoop(const std::vector<std::uint32_t>& loop);
    bool narrow(const std::vector<std::uint32_t>& loop) const;
    Eigen::Vector3f faceNormal(const Triangle& t) const;  // area-weighted
    Eigen::Vector3f cornerNormal(std::uint32_t v, std::uint32_t except) const;  // of v's faces but one
    bool upsideDown(const Triangle& t, std::uint32_t self) const;  // t points away from all three corners
    std::size_t turnOverUpsideDownFaces(std::span<const std::uint8_t> seam);
    // Faces with no face across any edge, beside a large surface, among `candidates`.
    void dropFlaps(std::vector<std::uint32_t> candidates);
    bool dropCornerOf(std::uint32_t face, std::vector<std::uint32_t>& dead);
    bool replaceRegion(const std::vector<std::uint32_t>& faces, std::vector<std::uint32_t>& dead);
    void keepEveryVertexInTheSurface(std::vector<std::uint32_t>& faces) const;
    static void splitAtRepeats(const std::vector<std::uint32_t>& walk, std::vector<std::vector<std::uint32_t>>& pieces);
    std::int64_t faceWith(std::uint32_t a, std::uint32_t b) const;  // the face that runs a -> b, or -1
    static Triangle sortedCorners(std::uint32_t a, std::uint32_t b, std::uint32_t c) noexcept;  // ascending
    void insert(const Triangle& t);

    std::span<const Eigen::Vector3f> points_;
    std::vector<Eigen::Vector3f> frame_;
    std::vector<Triangle> faces_;
    std::size_t deadFaces_ = 0;
    std::size_t firstFaceOfPass_ = 0;  // faces from this id on were added by closeSmallLoops' patches
    std::vector<std::uint32_t> touched_;  // corners of the faces removed since closeSmallLoops began
    std::vector<Eigen::Vector3f> cornerNormal_;  // closeLoop's scratch
    bool guardTurnedOver_ = false;  // closeSmallLoops with a seam: the guards against faces turned over
    bool lastRound_ = true;  // closeLoop closes a loop even with faces turned over
    std::vector<std::uint32_t> overlapping_;  // faces on the edges of a patch that only fits turned over
    std::vector<std::uint32_t> blockers_;  // faces in the way of a gap's patch (closeLoop)
    std::size_t narrowMaxEdges_ = 0;
    VertexFans vertexFaces_;
    Counts counts_;
};

}  // namespace lithoscan::recon
