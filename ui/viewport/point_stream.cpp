// PointStreamActor: blocks of points appended in place to one vtkPolyData (see point_stream.h).
#include "viewport/point_stream.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkTypeInt32Array.h>
#include <vtkUnsignedCharArray.h>

#include "geometry/head.h"

namespace lithoscan::ui {

Rgb headColour(Head head) noexcept {
    switch (head) {
        case Head::A: return {230, 40, 40};
        case Head::B: return {40, 200, 60};
        case Head::C: return {50, 90, 240};
        case Head::D: return {240, 210, 30};
        case Head::Unknown: break;
    }
    return {160, 160, 160};
}

struct PointStreamActor::Impl {
    vtkNew<vtkPoints> points;
    vtkNew<vtkUnsignedCharArray> colours;
    vtkNew<vtkCellArray> verts;
    vtkNew<vtkPolyData> poly;
    vtkNew<vtkPolyDataMapper> mapper;
    vtkNew<vtkActor> actor;
    vtkFloatArray* positions = nullptr;  // owned by `points`
    std::size_t count = 0;
    std::size_t reallocations = 0;
    std::size_t budget = 0;  // 0: draw every point
    std::size_t stride = 1;  // the drawn points are the multiples of stride below count
    std::size_t drawn = 0;   // connectivity entries

    Impl() {
        points->SetDataTypeToFloat();
        positions = vtkFloatArray::SafeDownCast(points->GetData());
        colours->SetNumberOfComponents(3);
        colours->SetName("colour");
        // One poly-vertex cell holds every point: its connectivity is 0..n-1 and grows with the
        // points; the offsets stay {0, n}. 32-bit ids halve the connectivity's memory.
        verts->Use32BitStorage();
        poly->SetPoints(points);
        poly->GetPointData()->SetScalars(colours);
        poly->SetVerts(verts);
        mapper->SetInputData(poly);
        mapper->SetScalarModeToUsePointData();
        mapper->SetColorModeToDirectScalars();
        mapper->ScalarVisibilityOn();
        actor->SetMapper(mapper);
        actor->GetProperty()->SetLighting(false);
        actor->GetProperty()->SetPointSize(2.0f);
        actor->PickableOn();
    }

    // Writes `offsets` = {0, n} for n drawn points (no cell at all while none is drawn).
    void setCellEnd(std::size_t n) {
        auto* offsets = verts->GetOffsetsArray32();
        offsets->Reset();
        offsets->InsertNextValue(0);
        if (n > 0) offsets->InsertNextValue(static_cast<vtkTypeInt32>(n));
    }

    void markModified() {
        positions->Modified();
        colours->Modified();
        verts->Modified();
        poly->Modified();
    }

    // Makes room for k more points and returns where they go.
    std::pair<float*, std::uint8_t*> grow(std::size_t k) {
        const auto n = static_cast<vtkIdType>(count);
        const auto add = static_cast<vtkIdType>(k);
        const vtkIdType before = positions->GetSize();
        float* xyz = positions->WritePointer(3 * n, 3 * add);  // VTK 9.1: capacity + request
        if (positions->GetSize() != before) ++reallocations;
        std::uint8_t* rgb = colours->WritePointer(3 * n, 3 * add);
        if (xyz == nullptr || rgb == nullptr) throw std::bad_alloc();
        // The block's drawn ids: the multiples of stride in [n, n + k).
        const std::size_t first = (count + stride - 1) / stride * stride;
        const std::size_t newIds = first < count + k ? (count + k - first + stride - 1) / stride : 0;
        if (newIds > 0) {
            auto* connectivity = verts->GetConnectivityArray32();
            vtkTypeInt32* ids = connectivity->WritePointer(static_cast<vtkIdType>(drawn), static_cast<vtkIdType>(newIds));
            if (ids == nullptr) throw std::bad_alloc();
            for (std::size_t i = 0; i < newIds; ++i) ids[i] = static_cast<vtkTypeInt32>(first + i * stride);
            drawn += newIds;
        }
        return {xyz, rgb};
    }

    // Halves the drawn set in place (keeps the multiples of 2 * stride) until it fits the budget.
    void fitBudget() {
        if (budget == 0) return;
        auto* connectivity = verts->GetConnectivityArray32();
        while (drawn > budget) {
            vtkTypeInt32* ids = connectivity->GetPointer(0);
            const std::size_t kept = (drawn + 1) / 2;  // ids[0] == 0 is a multiple of anything
            for (std::size_t i = 1; i < kept; ++i) ids[i] = ids[2 * i];
            drawn = kept;
            stride *= 2;
        }
        setLength(connectivity, drawn);
    }

    // Sets an array's length within its capacity (SetNumberOfValues(0) would free it).
    static void setLength(vtkTypeInt32Array* array, std::size_t n) {
        if (n == 0)
            array->Reset();
        else
            array->SetNumberOfValues(static_cast<vtkIdType>(n));  // within capacity: no copy
    }

    // Rebuilds the drawn set from scratch with the smallest power-of-two stride that fits.
    void redraw() {
        stride = 1;
        if (budget != 0)
            while ((count + stride - 1) / stride > budget) stride *= 2;
        drawn = (count + stride - 1) / stride;
        auto* connectivity = verts->GetConnectivityArray32();
        vtkTypeInt32* ids = connectivity->WritePointer(0, static_cast<vtkIdType>(drawn));
        if (drawn > 0 && ids == nullptr) throw std::bad_alloc();
        for (std::size_t i = 0; i < drawn; ++i) ids[i] = static_cast<vtkTypeInt32>(i * stride);
        setLength(connectivity, drawn);
        setCellEnd(drawn);
        markModified();
    }

    void finish(std::size_t k) {
        count += k;
        fitBudget();
        setCellEnd(drawn);
        markModified();
    }
};

PointStreamActor::PointStreamActor() : d_(std::make_unique<Impl>()) {}
PointStreamActor::~PointStreamActor() = default;

void PointStreamActor::append(std::span<const float> xyz, std::span<const std::uint8_t> rgb) {
    if (xyz.size() % 3 != 0 || rgb.size() != xyz.size())
        throw std::invalid_argument("PointStreamActor::append: xyz and rgb must hold 3 values per point");
    const std::size_t k = xyz.size() / 3;
    if (k == 0) return;
    auto [dstXyz, dstRgb] = d_->grow(k);
    std::memcpy(dstXyz, xyz.data(), xyz.size_bytes());
    std::memcpy(dstRgb, rgb.data(), rgb.size_bytes());
    d_->finish(k);
}

void PointStreamActor::append(std::span<const float> xyz, Rgb colour) {
    if (xyz.size() % 3 != 0) throw std::invalid_argument("PointStreamActor::append: xyz must hold 3 values per point");
    const std::size_t k = xyz.size() / 3;
    if (k == 0) return;
    auto [dstXyz, dstRgb] = d_->grow(k);
    std::memcpy(dstXyz, xyz.data(), xyz.size_bytes());
    for (std::size_t i = 0; i < k; ++i) {
        dstRgb[3 * i] = colour.r;
        dstRgb[3 * i + 1] = colour.g;
        dstRgb[3 * i + 2] = colour.b;
    }
    d_->finish(k);
}

void PointStreamActor::clear() {
    // Reset() empties an array and keeps its memory.
    d_->positions->Reset();
    d_->colours->Reset();
    d_->verts->GetConnectivityArray32()->Reset();
    d_->count = 0;
    d_->drawn = 0;
    d_->stride = 1;
    d_->setCellEnd(0);
    d_->markModified();
}

std::size_t PointStreamActor::size() const noexcept { return d_->count; }
std::size_t PointStreamActor::capacity() const noexcept { return static_cast<std::size_t>(d_->positions->GetSize() / 3); }
std::size_t PointStreamActor::reallocations() const noexcept { return d_->reallocations; }

void PointStreamActor::setDisplayBudget(std::size_t maxDrawnPoints) {
    d_->budget = maxDrawnPoints;
    d_->redraw();
}
std::size_t PointStreamActor::displayBudget() const noexcept { return d_->budget; }
std::size_t PointStreamActor::drawnCount() const noexcept { return d_->drawn; }

void PointStreamActor::setPointSize(float pixels) { d_->actor->GetProperty()->SetPointSize(pixels); }
float PointStreamActor::pointSize() const noexcept { return d_->actor->GetProperty()->GetPointSize(); }
void PointStreamActor::setVisible(bool visible) { d_->actor->SetVisibility(visible); }
bool PointStreamActor::isVisible() const noexcept { return d_->actor->GetVisibility() != 0; }

vtkActor* PointStreamActor::actor() const noexcept { return d_->actor; }
vtkPolyData* PointStreamActor::polyData() const noexcept { return d_->poly; }

}  // namespace lithoscan::ui
