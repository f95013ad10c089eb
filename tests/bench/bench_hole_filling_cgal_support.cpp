#include "bench_hole_filling_cgal_support.h"

#include <chrono>
#include <iterator>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

namespace lithoscan::bench {

IndexedMesh cgalFillHoles(const IndexedMesh& mesh, std::size_t maxEdges, CgalFillFigures& fig) {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Mesh = CGAL::Surface_mesh<K::Point_3>;
    namespace PMP = CGAL::Polygon_mesh_processing;
    Mesh sm;
    std::vector<Mesh::Vertex_index> v;
    v.reserve(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const auto p = mesh.vertices.position(i);
        v.push_back(sm.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
    }
    for (const Triangle& t : mesh.triangles) sm.add_face(v[t[0]], v[t[1]], v[t[2]]);
    const std::size_t oldFaces = sm.number_of_faces();
    const std::size_t oldVertices = sm.number_of_vertices();
    // Timed from the detection of the holes on, as fillHoles is.
    const auto start = std::chrono::steady_clock::now();
    std::vector<Mesh::Halfedge_index> cycles;
    PMP::extract_boundary_cycles(sm, std::back_inserter(cycles));
    fig.holes = cycles.size();
    for (const auto h : cycles) {
        std::size_t edges = 0;
        for (auto e : CGAL::halfedges_around_face(h, sm)) {
            (void)e;
            ++edges;
        }
        if (maxEdges > 0 && edges > maxEdges) continue;
        std::vector<Mesh::Face_index> faces;
        std::vector<Mesh::Vertex_index> vertices;
        const auto r = PMP::triangulate_refine_and_fair_hole(sm, h, std::back_inserter(faces), std::back_inserter(vertices));
        ++fig.filled;
        if (std::get<0>(r)) ++fig.faired;
    }
    fig.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fig.newPoints = sm.number_of_vertices() - oldVertices;
    fig.newTriangles = sm.number_of_faces() - oldFaces;
    // Back to plain arrays (nothing was removed: indices are dense; faces added come last).
    IndexedMesh out;
    for (auto vi : sm.vertices()) {
        const auto& p = sm.point(vi);
        out.vertices.addPoint(Eigen::Vector3f(float(p.x()), float(p.y()), float(p.z())));
    }
    for (auto f : sm.faces()) {
        Triangle t{};
        int k = 0;
        for (auto vi : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
            if (k < 3) t[k] = static_cast<std::uint32_t>(vi.idx());
            ++k;
        }
        out.triangles.push_back(t);
        out.faceLabels.push_back(static_cast<std::size_t>(f.idx()) >= oldFaces ? kLabelFilled : kLabelNone);
    }
    return out;
}

}  // namespace lithoscan::bench
