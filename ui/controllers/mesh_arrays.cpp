// Meshes as flat arrays (mesh_arrays.h).
#include "controllers/mesh_arrays.h"

#include <algorithm>

#include "catalogue/catalogue.h"
#include "catalogue/catalogue_errors.h"
#include "mesh/tri_mesh.h"

namespace lithoscan::ui {

MeshArrays toArrays(const IndexedMesh& mesh) {
    MeshArrays a;
    const std::size_t n = mesh.vertices.size();
    a.xyz.resize(3 * n);
    const auto &x = mesh.vertices.xs(), &y = mesh.vertices.ys(), &z = mesh.vertices.zs();
    for (std::size_t i = 0; i < n; ++i) {
        a.xyz[3 * i] = x[i];
        a.xyz[3 * i + 1] = y[i];
        a.xyz[3 * i + 2] = z[i];
    }
    a.triangles.resize(3 * mesh.triangles.size());
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
        std::copy(mesh.triangles[f].begin(), mesh.triangles[f].end(), a.triangles.begin() + static_cast<std::ptrdiff_t>(3 * f));
    a.labels = mesh.faceLabels;
    a.labels.resize(mesh.triangles.size(), 0);
    return a;
}

MeshArrays loadArtifactMesh(const std::string& location, std::int64_t artifactId, const std::string& set) {
    cat::Catalogue c = cat::Catalogue::open(location);
    MeshArrays a = toArrays(toIndexedMesh(c.loadMesh(artifactId)));
    const auto sets = c.annotationSets(artifactId);
    if (std::find(sets.begin(), sets.end(), set) != sets.end()) {
        cat::AnnotationSet s = c.loadAnnotations(artifactId, set);
        if (s.faceLabels.size() == a.faceCount()) a.labels = std::move(s.faceLabels);
    }
    return a;
}

}  // namespace lithoscan::ui
