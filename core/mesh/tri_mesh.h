// TriMesh: the OpenMesh half-edge triangle mesh the processing stages and the catalogue use,
// with the properties the program relies on: per-face label (persistent, so OpenMesh's OM
// format stores it) and vertex and face normals.
#pragma once

#include <cstdint>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "mesh/indexed_mesh.h"

namespace lithoscan {

struct TriMeshTraits : public OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3f;
    using Normal = OpenMesh::Vec3f;
    VertexAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Status);
    FaceAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Status);
    EdgeAttributes(OpenMesh::Attributes::Status);
    HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge);
};

class TriMesh : public OpenMesh::TriMesh_ArrayKernelT<TriMeshTraits> {
public:
    // "label", not "f:label": OpenMesh's OM writer skips properties named like its own
    // ("x:name"), and this name must survive the catalogue's OM files.
    static constexpr const char* kFaceLabelProperty = "label";

    TriMesh();

    std::int32_t faceLabel(FaceHandle f) const { return property(label_, f); }
    void setFaceLabel(FaceHandle f, std::int32_t label) { property(label_, f) = label; }
    OpenMesh::FPropHandleT<std::int32_t> labelProperty() const noexcept { return label_; }

private:
    OpenMesh::FPropHandleT<std::int32_t> label_;
};

struct TriMeshConversion {
    std::size_t facesOnDuplicatedVertices = 0;  // faces OpenMesh refused as non-manifold
    std::size_t droppedDegenerateFaces = 0;     // faces that repeat a vertex index
};

// Builds a TriMesh from an IndexedMesh. A face that would make an edge or vertex non-manifold
// is kept on fresh copies of its vertices (as OpenMesh's own importer does), so no face is lost;
// faces with a repeated index cannot exist in a half-edge mesh and are counted and dropped.
TriMesh toTriMesh(const IndexedMesh& mesh, TriMeshConversion* report = nullptr);

// Face normals, then vertex normals (the normalised sum of the faces' normals, as OpenMesh's
// update_normals computes them, to the bit), on all cores: OpenMesh's own take 0.09 s for 300k
// faces on one, which is half of what loading a mesh from the catalogue may cost.
void updateNormalsInParallel(TriMesh& mesh);

// Plain arrays from a TriMesh; deleted elements are skipped and indices compacted.
IndexedMesh toIndexedMesh(const TriMesh& mesh);

}  // namespace lithoscan
