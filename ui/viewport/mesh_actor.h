// MeshActor: a triangle mesh given as plain arrays (core's IndexedMesh layout: float xyz per
// vertex, uint32 vertex triples, optional int32 label per face) drawn as one shaded VTK actor
// with a colour per face, for the inspection and annotation pages.
//
// Faces are coloured through cell data (RGB, drawn as direct scalars), so recolouring after a
// label edit rewrites one byte triple per face and never touches positions, triangles or
// normals (setFaceLabels, setFaceColours, paintFaces). Vertex normals are area-weighted sums
// of the faces' normals, computed here rather than with vtkPolyDataNormals, which would split
// vertices at sharp edges and renumber them: face ids must stay those of the mesh, for picking.
//
// VTK types stay in the .cpp (pimpl); vtkActor is only forward-declared, for VtkViewport.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "viewport/colour.h"

class vtkActor;
class vtkPolyData;

namespace lithoscan::ui {

class MeshActor {
public:
    MeshActor();
    ~MeshActor();
    MeshActor(const MeshActor&) = delete;
    MeshActor& operator=(const MeshActor&) = delete;

    // Replaces the geometry. xyz holds 3 floats per vertex, triangles 3 vertex indices per face,
    // labels nothing or one label per face (coloured by `colours`; no labels: the fallback
    // colour). Throws std::invalid_argument on sizes that disagree or indices out of range.
    void setMesh(std::span<const float> xyz, std::span<const std::uint32_t> triangles, std::span<const std::int32_t> labels = {},
                 const LabelColours& colours = {});

    // Recolours every face from its label (one per face), or from 3 bytes per face.
    void setFaceLabels(std::span<const std::int32_t> labels, const LabelColours& colours);
    void setFaceColours(std::span<const std::uint8_t> rgb);
    // Recolours the listed faces only (a brush stroke); ids out of range throw.
    void paintFaces(std::span<const std::uint32_t> faces, Rgb colour);
    Rgb faceColour(std::size_t face) const;

    std::size_t vertexCount() const noexcept;
    std::size_t faceCount() const noexcept;

    void setVisible(bool visible);
    bool isVisible() const noexcept;

    vtkActor* actor() const noexcept;
    vtkPolyData* polyData() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> d_;
};

}  // namespace lithoscan::ui
