#include "mesh/tri_mesh.h"

#include <mutex>
#include <vector>

#include <OpenMesh/Core/System/omstream.hh>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace lithoscan {
namespace {

// OpenMesh reports every face that add_face refuses on its error stream (omerr: "PolyMeshT::
// add_face: complex vertex", "patch re-linking failed"). toTriMesh expects such faces, keeps
// them on copied vertices and counts them, so these lines would only be noise on the user's
// console. omerr is one flag for the process: conversions on several threads share it through
// a count, and it is on again when the last one ends.
class QuietOpenMeshErrors {
public:
    QuietOpenMeshErrors() {
        const std::lock_guard lock(mutex());
        if (count()++ == 0) ::omerr().disable();
    }
    ~QuietOpenMeshErrors() {
        const std::lock_guard lock(mutex());
        if (--count() == 0) ::omerr().enable();
    }
    QuietOpenMeshErrors(const QuietOpenMeshErrors&) = delete;
    QuietOpenMeshErrors& operator=(const QuietOpenMeshErrors&) = delete;

private:
    static std::mutex& mutex() {
        static std::mutex m;
        return m;
    }
    static int& count() {
        static int n = 0;
        return n;
    }
};

}  // namespace

TriMesh::TriMesh() {
    add_property(label_, kFaceLabelProperty);
    property(label_).set_persistent(true);
}

void updateNormalsInParallel(TriMesh& mesh) {
    const auto nf = mesh.n_faces(), nv = mesh.n_vertices();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nf, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            const TriMesh::FaceHandle f(static_cast<int>(i));
            mesh.set_normal(f, mesh.calc_face_normal(f));
        }
    });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            const TriMesh::VertexHandle v(static_cast<int>(i));
            mesh.set_normal(v, mesh.calc_vertex_normal(v));
        }
    });
}

TriMesh toTriMesh(const IndexedMesh& in, TriMeshConversion* report) {
    const QuietOpenMeshErrors quiet;
    TriMesh mesh;
    TriMeshConversion stats;
    const PointCloud& v = in.vertices;
    mesh.reserve(v.size(), in.triangles.size() * 3 / 2, in.triangles.size());
    std::vector<TriMesh::VertexHandle> handle(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        const Eigen::Vector3f p = v.position(i);
        handle[i] = mesh.add_vertex(TriMesh::Point(p.x(), p.y(), p.z()));
        if (v.hasNormals()) {
            const Eigen::Vector3f n = v.normal(i);
            mesh.set_normal(handle[i], TriMesh::Normal(n.x(), n.y(), n.z()));
        }
    }
    for (std::size_t f = 0; f < in.triangles.size(); ++f) {
        const Triangle& t = in.triangles[f];
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
            ++stats.droppedDegenerateFaces;
            continue;
        }
        TriMesh::FaceHandle fh = mesh.add_face(handle[t[0]], handle[t[1]], handle[t[2]]);
        if (!fh.is_valid()) {
            TriMesh::VertexHandle copy[3];
            for (int k = 0; k < 3; ++k) {
                copy[k] = mesh.add_vertex(mesh.point(handle[t[k]]));
                mesh.set_normal(copy[k], mesh.normal(handle[t[k]]));
            }
            fh = mesh.add_face(copy[0], copy[1], copy[2]);
            ++stats.facesOnDuplicatedVertices;
        }
        mesh.setFaceLabel(fh, in.hasFaceLabels() ? in.faceLabels[f] : kLabelNone);
    }
    if (!v.hasNormals()) mesh.update_vertex_normals();
    mesh.update_face_normals();
    if (report) *report = stats;
    return mesh;
}

IndexedMesh toIndexedMesh(const TriMesh& mesh) {
    IndexedMesh out;
    std::vector<std::uint32_t> index(mesh.n_vertices(), UINT32_MAX);
    out.vertices.enableNormals();
    out.vertices.reserve(mesh.n_vertices());
    for (auto vh : mesh.vertices()) {
        if (mesh.status(vh).deleted()) continue;
        index[vh.idx()] = static_cast<std::uint32_t>(out.vertices.size());
        const auto& p = mesh.point(vh);
        const auto& n = mesh.normal(vh);
        out.vertices.addPoint({p[0], p[1], p[2]}, {n[0], n[1], n[2]});
    }
    out.triangles.reserve(mesh.n_faces());
    out.faceLabels.reserve(mesh.n_faces());
    for (auto fh : mesh.faces()) {
        if (mesh.status(fh).deleted()) continue;
        Triangle t{};
        int k = 0;
        for (auto vh : mesh.fv_range(fh)) t[k++] = index[vh.idx()];
        out.triangles.push_back(t);
        out.faceLabels.push_back(mesh.faceLabel(fh));
    }
    return out;
}

}  // namespace lithoscan
