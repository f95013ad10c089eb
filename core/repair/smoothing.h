// Smoothing of the points a hole filling added. Laplacian smoothing with the border fixed is
// the seed paper's last step (section V, its reference [20]): it evens out the new points but
// leaves the patch as flat as its border (C0). Fairing goes beyond the paper: the new points
// are placed where the bi-Laplacian (umbrella operator applied twice) vanishes, with the
// border and the ring of surrounding vertices beyond it fixed, so that the patch meets its
// surroundings with a continuous tangent plane (Kobbelt, Campagna, Vorsatz and Seidel,
// "Interactive multi-resolution modeling on arbitrary meshes", SIGGRAPH 1998; Liepa, "Filling
// holes in meshes", SGP 2003, section 5). Solved directly with Eigen's sparse Cholesky.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"

namespace lithoscan::repair {

// Vertices joined to each vertex by an edge of `faces`, sorted, no repeats, in CSR form:
// the neighbours of v are neighbour[start[v] .. start[v+1]).
struct Adjacency {
    std::vector<std::uint32_t> start, neighbour;
    std::span<const std::uint32_t> of(std::size_t v) const noexcept {
        return {neighbour.data() + start[v], neighbour.data() + start[v + 1]};
    }
};
Adjacency adjacency(std::size_t vertexCount, std::span<const Triangle> faces);
// The same as one list per vertex.
std::vector<std::vector<std::uint32_t>> vertexNeighbours(std::size_t vertexCount, std::span<const Triangle> faces);

// `iterations` Jacobi steps of the uniform Laplacian x <- x + lambda (mean(neighbours) - x) on
// the vertices with free[v] set; the others stay where they are.
void laplacianSmooth(std::vector<Eigen::Vector3f>& points, std::span<const Triangle> faces,
                     std::span<const std::uint8_t> free, int iterations, float lambda = 0.5f);
// The same with the adjacency of `faces` given (built once for smoothing and fairing).
void laplacianSmooth(std::vector<Eigen::Vector3f>& points, std::span<const Triangle> faces, const Adjacency& adjacency,
                     std::span<const std::uint8_t> free, int iterations, float lambda = 0.5f);

// Places the free vertices where the graph bi-Laplacian (L = D - A, applied twice) vanishes,
// the other vertices fixed. Every free vertex needs its neighbours' neighbourhoods complete
// in `faces` (for hole filling: the faces at the border vertices). Returns false and changes
// nothing when the system cannot be solved (a free part that touches no fixed vertex).
// `screen` > 0 solves (L^2 + screen I) x = screen x0 instead (x0 the points as given, the
// minimum of x^T L^2 x + screen |x - x0|^2): a low-pass filter of x0 rather than its
// replacement. A departure from x0 of wavelength w hops is damped when (2 pi / w)^4 exceeds
// `screen`: 0.01 fairs what is shorter than about 20 hops and keeps what is longer. Hole
// filling uses it to keep the shape the couple curves gave a large patch on a strongly curved
// surface (couple_curve.h), which the bi-Laplacian alone flattens.
bool fairBiLaplacian(std::vector<Eigen::Vector3f>& points, std::span<const Triangle> faces,
                     std::span<const std::uint8_t> free, double screen = 0.0);
bool fairBiLaplacian(std::vector<Eigen::Vector3f>& points, std::span<const Triangle> faces, const Adjacency& adjacency,
                     std::span<const std::uint8_t> free, double screen = 0.0);

}  // namespace lithoscan::repair
