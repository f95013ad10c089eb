// MeshActor: plain mesh arrays -> vtkPolyData with per-face colours and vertex normals (see
// mesh_actor.h).
#include "viewport/mesh_actor.h"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkTypeInt32Array.h>
#include <vtkUnsignedCharArray.h>

namespace lithoscan::ui {
namespace {

// Area-weighted vertex normals: the sum of the unnormalised face normals (|n| = 2 * area).
void vertexNormals(std::span<const float> xyz, std::span<const std::uint32_t> tris, float* out) {
    const std::size_t nv = xyz.size() / 3;
    std::memset(out, 0, nv * 3 * sizeof(float));
    for (std::size_t f = 0; f + 2 < tris.size(); f += 3) {
        const float* a = &xyz[3 * std::size_t{tris[f]}];
        const float* b = &xyz[3 * std::size_t{tris[f + 1]}];
        const float* c = &xyz[3 * std::size_t{tris[f + 2]}];
        const float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const float v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const float n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        for (int k = 0; k < 3; ++k) {
            float* o = out + 3 * std::size_t{tris[f + static_cast<std::size_t>(k)]};
            o[0] += n[0];
            o[1] += n[1];
            o[2] += n[2];
        }
    }
    for (std::size_t i = 0; i < nv; ++i) {
        float* o = out + 3 * i;
        const float len = std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
        if (len > 0.0f) {
            o[0] /= len;
            o[1] /= len;
            o[2] /= len;
        } else {
            o[2] = 1.0f;  // an isolated vertex: any unit vector
        }
    }
}

}  // namespace

struct MeshActor::Impl {
    vtkNew<vtkPolyData> poly;
    vtkNew<vtkUnsignedCharArray> colours;
    vtkNew<vtkPolyDataMapper> mapper;
    vtkNew<vtkActor> actor;
    std::size_t vertices = 0;
    std::size_t faces = 0;

    Impl() {
        colours->SetNumberOfComponents(3);
        colours->SetName("face colour");
        mapper->SetInputData(poly);
        mapper->SetScalarModeToUseCellData();
        mapper->SetColorModeToDirectScalars();
        mapper->ScalarVisibilityOn();
        actor->SetMapper(mapper);
        auto* property = actor->GetProperty();
        property->SetAmbient(0.15);
        property->SetDiffuse(0.85);
        property->SetSpecular(0.1);
        property->SetSpecularPower(20.0);
        actor->PickableOn();
    }

    void coloursChanged() {
        colours->Modified();
        poly->Modified();
    }
};

MeshActor::MeshActor() : d_(std::make_unique<Impl>()) {}
MeshActor::~MeshActor() = default;

void MeshActor::setMesh(std::span<const float> xyz, std::span<const std::uint32_t> triangles,
                        std::span<const std::int32_t> labels, const LabelColours& colours) {
    if (xyz.size() % 3 != 0 || triangles.size() % 3 != 0)
        throw std::invalid_argument("MeshActor::setMesh: xyz and triangles need 3 values each");
    const std::size_t nv = xyz.size() / 3;
    const std::size_t nf = triangles.size() / 3;
    if (!labels.empty() && labels.size() != nf)
        throw std::invalid_argument("MeshActor::setMesh: " + std::to_string(labels.size()) + " labels for " + std::to_string(nf) +
                                    " faces");
    if (nv > 0x7fffffffu) throw std::invalid_argument("MeshActor::setMesh: too many vertices");
    for (std::uint32_t v : triangles)
        if (v >= nv)
            throw std::invalid_argument("MeshActor::setMesh: vertex index " + std::to_string(v) + " out of range (" +
                                        std::to_string(nv) + " vertices)");

    vtkNew<vtkFloatArray> positions;
    positions->SetNumberOfComponents(3);
    positions->SetNumberOfTuples(static_cast<vtkIdType>(nv));
    std::memcpy(positions->GetPointer(0), xyz.data(), xyz.size_bytes());
    vtkNew<vtkPoints> points;
    points->SetData(positions);

    vtkNew<vtkFloatArray> normals;
    normals->SetName("Normals");
    normals->SetNumberOfComponents(3);
    normals->SetNumberOfTuples(static_cast<vtkIdType>(nv));
    vertexNormals(xyz, triangles, normals->GetPointer(0));

    // The triangles' indices become the cell array's connectivity as they are (32-bit storage,
    // offsets generated for a fixed cell size of 3).
    vtkNew<vtkTypeInt32Array> connectivity;
    connectivity->SetNumberOfTuples(static_cast<vtkIdType>(triangles.size()));
    std::memcpy(connectivity->GetPointer(0), triangles.data(), triangles.size_bytes());
    vtkNew<vtkCellArray> polys;
    if (!polys->SetData(3, connectivity)) throw std::invalid_argument("MeshActor::setMesh: VTK refused the triangles");

    d_->poly->Initialize();
    d_->poly->SetPoints(points);
    d_->poly->SetPolys(polys);
    d_->poly->GetPointData()->SetNormals(normals);
    d_->colours->SetNumberOfTuples(static_cast<vtkIdType>(nf));
    d_->poly->GetCellData()->SetScalars(d_->colours);
    d_->vertices = nv;
    d_->faces = nf;
    if (labels.empty()) {
        const Rgb c = colours.fallback;
        std::uint8_t* out = d_->colours->GetPointer(0);
        for (std::size_t f = 0; f < nf; ++f) {
            out[3 * f] = c.r;
            out[3 * f + 1] = c.g;
            out[3 * f + 2] = c.b;
        }
        d_->coloursChanged();
    } else {
        setFaceLabels(labels, colours);
    }
}

void MeshActor::setFaceLabels(std::span<const std::int32_t> labels, const LabelColours& colours) {
    if (labels.size() != d_->faces)
        throw std::invalid_argument("MeshActor::setFaceLabels: " + std::to_string(labels.size()) + " labels for " +
                                    std::to_string(d_->faces) + " faces");
    std::uint8_t* out = d_->colours->GetPointer(0);
    // Labels come in runs (a scar's faces are neighbours), so remember the last lookup.
    std::int32_t last = 0;
    Rgb c = colours(0);
    for (std::size_t f = 0; f < labels.size(); ++f) {
        if (labels[f] != last) {
            last = labels[f];
            c = colours(last);
        }
        out[3 * f] = c.r;
        out[3 * f + 1] = c.g;
        out[3 * f + 2] = c.b;
    }
    d_->coloursChanged();
}

void MeshActor::setFaceColours(std::span<const std::uint8_t> rgb) {
    if (rgb.size() != 3 * d_->faces) throw std::invalid_argument("MeshActor::setFaceColours: need 3 bytes per face");
    if (!rgb.empty()) std::memcpy(d_->colours->GetPointer(0), rgb.data(), rgb.size_bytes());
    d_->coloursChanged();
}

void MeshActor::paintFaces(std::span<const std::uint32_t> faces, Rgb colour) {
    std::uint8_t* out = d_->colours->GetPointer(0);
    for (std::uint32_t f : faces) {
        if (f >= d_->faces) throw std::invalid_argument("MeshActor::paintFaces: face " + std::to_string(f) + " out of range");
        out[3 * std::size_t{f}] = colour.r;
        out[3 * std::size_t{f} + 1] = colour.g;
        out[3 * std::size_t{f} + 2] = colour.b;
    }
    d_->coloursChanged();
}

Rgb MeshActor::faceColour(std::size_t face) const {
    if (face >= d_->faces) throw std::out_of_range("MeshActor::faceColour: face out of range");
    const std::uint8_t* c = d_->colours->GetPointer(3 * static_cast<vtkIdType>(face));
    return {c[0], c[1], c[2]};
}

std::size_t MeshActor::vertexCount() const noexcept { return d_->vertices; }
std::size_t MeshActor::faceCount() const noexcept { return d_->faces; }
void MeshActor::setVisible(bool visible) { d_->actor->SetVisibility(visible); }
bool MeshActor::isVisible() const noexcept { return d_->actor->GetVisibility() != 0; }
vtkActor* MeshActor::actor() const noexcept { return d_->actor; }
vtkPolyData* MeshActor::polyData() const noexcept { return d_->poly; }

}  // namespace lithoscan::ui
