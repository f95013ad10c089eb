// Consistent face orientation. Reconstruction builds triangles as unordered vertex triples
// (Gopi's rings do not need signed normals), so the orientation is decided here, once, over
// the whole surface: faces are flipped to agree across every edge they share with one other
// face (breadth-first over each connected part), and each part is then turned outward.
#pragma once

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"

namespace lithoscan {

struct OrientationReport {
    std::size_t components = 0;
    std::size_t flippedFaces = 0;
    std::size_t conflictingEdges = 0;  // edges whose two faces could not be made to agree
    std::vector<std::uint32_t> conflictingFaces;  // the faces on those edges, ascending (and those cut at twists)
    std::size_t twistedFaces = 0;  // faces cut out where the surface is twisted (with positions)
    // Directed half-edges that no face runs while one face runs their reverse: the borders of
    // the surface's gaps, each running the way a face filling the gap would (sorted).
    std::vector<std::pair<std::uint32_t, std::uint32_t>> borderHalfEdges;
};

// Which faces meet across which edges: pairs of faces on an edge of exactly two faces, and the
// edges (as vertex pairs lo < hi) of exactly one face. Independent of the faces' orientation.
struct FaceAdjacency {
    struct Single {
        std::uint32_t face, lo, hi;
    };
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    std::vector<Single> single;
};

// By sorting all half-edges; a caller that keeps faces per vertex can build it cheaper.
FaceAdjacency faceAdjacency(const std::vector<Triangle>& faces);

// Flips faces so that faces sharing an edge run it in opposite directions, breadth-first over
// each part connected through edges of exactly two faces. Which way each part faces is left
// as it comes; orientOutward decides that.
OrientationReport makeOrientationConsistent(std::vector<Triangle>& faces);
OrientationReport makeOrientationConsistent(std::vector<Triangle>& faces, const FaceAdjacency& adjacency);

// The same from the faces across each face's edges, as a caller that keeps faces per vertex
// finds them in parallel: across[3 f + k] is the face on the other side of the edge from
// corner k to corner k + 1 of faces[f] (as the faces are when called), kNoFace where no other
// face has that edge (a border), kManyFaces where two or more others have it.
constexpr std::uint32_t kNoFace = UINT32_MAX;
constexpr std::uint32_t kManyFaces = UINT32_MAX - 1;
// `component`, when given, gets each face's part (0 .. components - 1, in the order of each
// part's lowest face): parts connected through edges of exactly two faces.
// With `positions`, where the flood leaves faces that disagree because the surface is twisted
// somewhere, the faces at each twist are found (a short cycle of faces along which the
// orientation turns over, cut at its most folded edge), reported with the conflicting faces
// and left out of a second flood, so that the faces reported are those at the twists rather
// than a line across the surface wherever the flood's fronts met.
OrientationReport makeOrientationConsistent(std::vector<Triangle>& faces, std::span<const std::uint32_t> across,
                                            std::vector<std::uint32_t>* component = nullptr,
                                            std::span<const Eigen::Vector3f> positions = {});

// Turns each connected part of an already consistent mesh outward (see orientFaces).
void orientOutward(IndexedMesh& mesh, std::span<const Eigen::Vector3f> referenceNormals = {});
void orientOutward(std::span<const Eigen::Vector3f> positions, std::vector<Triangle>& faces,
                   std::span<const Eigen::Vector3f> referenceNormals = {});

// Outward means: where `referenceNormals` (one per vertex, e.g. oriented towards the head that
// saw the point) are given, the side they favour; otherwise the side that makes the part's
// signed volume about its centroid positive, which is outward for a closed or nearly closed
// artifact.
OrientationReport orientFaces(IndexedMesh& mesh, std::span<const Eigen::Vector3f> referenceNormals = {});

// Area-weighted vertex normals from the faces (enables the vertex normal channel); a vertex
// without faces gets +z.
void computeVertexNormals(IndexedMesh& mesh);
std::vector<Eigen::Vector3f> vertexNormals(std::span<const Eigen::Vector3f> positions, const std::vector<Triangle>& faces);

}  // namespace lithoscan
