// PointStreamActor: blocks of points appended in place to chunks of vtkPolyData (see point_stream.h).
#include "viewport/point_stream.h"

#include <algorithm>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include <vtkActor.h>
#include <vtkAssembly.h>
#include <vtkCellArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkOpenGLPolyDataMapper.h>
#include <vtkOpenGLVertexBufferObject.h>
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

namespace {

constexpr std::size_t kChunkPoints = PointStreamActor::kChunkPoints;
constexpr std::size_t kColourBytes = 4;  // RGBA
constexpr vtkIdType kColourComponents = 4;

// Sets an array's length within its capacity (SetNumberOfValues(0) would free it).
template <class Array>
void setLength(Array* array, std::size_t n) {
    if (n == 0)
        array->Reset();
    else
        array->SetNumberOfValues(static_cast<vtkIdType>(n));  // within capacity: no copy
}

// One chunk of the cloud: global point ids [base, base + count), its own data set and actor.
struct Chunk {
    vtkNew<vtkPoints> points;
    vtkNew<vtkUnsignedCharArray> colours;
    vtkNew<vtkCellArray> verts;
    vtkNew<vtkPolyData> poly;
    vtkNew<vtkPolyDataMapper> mapper;
    vtkNew<vtkActor> actor;
    vtkFloatArray* positions = nullptr;  // owned by `points`
    std::size_t base = 0;
    std::size_t count = 0;
    std::size_t drawn = 0;  // connectivity entries
    // A full chunk's points are stored in a fixed pseudo-random order, order[i] being the
    // arrival (local id) of the point stored at i; its drawn set is then a prefix 0..drawn-1.
    // A prefix is a uniform sample and a compact index range: Mesa's draw module shades every
    // vertex between the lowest and the highest index drawn, so a stride over a chunk would cost
    // the whole chunk however few points it draws.
    vtkNew<vtkTypeInt32Array> order;
    bool shuffled = false;

    Chunk(std::size_t firstId, std::size_t reserve, float pointSize) : base(firstId) {
        points->SetDataTypeToFloat();
        positions = vtkFloatArray::SafeDownCast(points->GetData());
        // RGBA, opaque: VTK uploads 4-byte colours as they are, where 3-byte ones went through
        // vtkScalarsToColors::ConvertToRGBA into a fresh array at every upload of the chunk.
        colours->SetNumberOfComponents(static_cast<int>(kColourComponents));
        colours->SetName("colour");
        if (reserve > 0) {
            // Allocated whole: a fresh array grows to exactly the request; Reset keeps it.
            positions->SetNumberOfTuples(static_cast<vtkIdType>(reserve));
            positions->Reset();
            colours->SetNumberOfTuples(static_cast<vtkIdType>(reserve));
            colours->Reset();
        }
        // One poly-vertex cell holds the drawn points: its connectivity grows with them; the
        // offsets stay {0, n}. 32-bit ids halve the connectivity's memory.
        verts->Use32BitStorage();
        vtkNew<vtkIdTypeArray> idBase;
        idBase->SetName(PointStreamActor::kIdBaseArray);
        idBase->InsertNextValue(static_cast<vtkIdType>(base));
        poly->GetFieldData()->AddArray(idBase);
        order->SetName(PointStreamActor::kOrderArray);
        poly->GetFieldData()->AddArray(order);
        poly->SetPoints(points);
        poly->GetPointData()->SetScalars(colours);
        poly->SetVerts(verts);
        mapper->SetInputData(poly);
        // Board millimetres fit a float's precision as they are: without VTK's automatic
        // shift and scale the positions go to OpenGL as one copy, not a conversion per value.
        if (auto* gl = vtkOpenGLPolyDataMapper::SafeDownCast(mapper))
            gl->SetVBOShiftScaleMethod(vtkOpenGLVertexBufferObject::DISABLE_SHIFT_SCALE);
        mapper->SetScalarModeToUsePointData();
        mapper->SetColorModeToDirectScalars();
        mapper->ScalarVisibilityOn();
        actor->SetMapper(mapper);
        actor->GetProperty()->SetLighting(false);
        actor->GetProperty()->SetPointSize(pointSize);
        actor->PickableOn();
        actor->SetVisibility(false);  // until it holds a point (empty bounds would count)
        setCellEnd();
    }

    std::size_t capacity() const { return static_cast<std::size_t>(positions->GetSize() / 3); }

    // Writes `offsets` = {0, n} for n drawn points (no cell at all while none is drawn).
    void setCellEnd() {
        auto* offsets = verts->GetOffsetsArray32();
        offsets->Reset();
        offsets->InsertNextValue(0);
        if (drawn > 0) offsets->InsertNextValue(static_cast<vtkTypeInt32>(drawn));
    }

    // New points: the chunk's arrays go to OpenGL again at the next frame.
    void markModified() {
        positions->Modified();
        colours->Modified();
        markDrawnModified();
    }
    // Only the drawn set changed: the index buffer is rebuilt, the points stay uploaded.
    void markDrawnModified() {
        verts->Modified();
        poly->Modified();
        actor->SetVisibility(count > 0);
    }

    // Appends the drawn ids (global multiples of stride) among the local ids [from, to).
    void drawRange(std::size_t from, std::size_t to, std::size_t stride) {
        const std::size_t g = base + from;
        const std::size_t first = (g + stride - 1) / stride * stride - base;
        if (first >= to) return;
        const std::size_t n = (to - first + stride - 1) / stride;
        auto* connectivity = verts->GetConnectivityArray32();
        vtkTypeInt32* ids = connectivity->WritePointer(static_cast<vtkIdType>(drawn), static_cast<vtkIdType>(n));
        if (ids == nullptr) throw std::bad_alloc();
        for (std::size_t i = 0; i < n; ++i) ids[i] = static_cast<vtkTypeInt32>(first + i * stride);
        drawn += n;
    }

    // How many of the chunk's ids are global multiples of stride.
    std::size_t multiples(std::size_t stride) const {
        if (count == 0) return 0;
        const std::size_t first = (base + stride - 1) / stride * stride;
        return first < base + count ? (base + count - first + stride - 1) / stride : 0;
    }

    // A shuffled chunk draws the prefix 0..n-1 of its stored points.
    void drawPrefix(std::size_t n) {
        auto* connectivity = verts->GetConnectivityArray32();
        vtkTypeInt32* ids = connectivity->WritePointer(0, static_cast<vtkIdType>(n));
        if (n > 0 && ids == nullptr) throw std::bad_alloc();
        for (std::size_t i = 0; i < n; ++i) ids[i] = static_cast<vtkTypeInt32>(i);
        setLength(connectivity, n);
        drawn = n;
        setCellEnd();
    }

    // Keeps the drawn ids that are global multiples of `stride` (a multiple of the old one), in
    // their order; a shuffled chunk keeps as many, as a shorter prefix.
    void thin(std::size_t stride) {
        if (shuffled) {
            drawn = std::min(drawn, multiples(stride));
            setLength(verts->GetConnectivityArray32(), drawn);
            setCellEnd();
            return;
        }
        auto* connectivity = verts->GetConnectivityArray32();
        vtkTypeInt32* ids = connectivity->GetPointer(0);
        std::size_t kept = 0;
        for (std::size_t i = 0; i < drawn; ++i)
            if ((base + static_cast<std::size_t>(ids[i])) % stride == 0) ids[kept++] = ids[i];
        drawn = kept;
        setLength(connectivity, drawn);
        setCellEnd();
    }

    // Stores a full chunk's points in a fixed pseudo-random order (see `order`) and draws the
    // prefix as many as its stride allows. Once per chunk: O(chunk).
    void shuffle(std::size_t stride) {
        std::vector<vtkTypeInt32> perm(count);
        for (std::size_t i = 0; i < count; ++i) perm[i] = static_cast<vtkTypeInt32>(i);
        std::minstd_rand rng(static_cast<std::minstd_rand::result_type>(base / kChunkPoints + 1));
        std::shuffle(perm.begin(), perm.end(), rng);
        std::vector<float> xyz(positions->GetPointer(0), positions->GetPointer(0) + 3 * count);
        std::vector<std::uint8_t> rgb(colours->GetPointer(0), colours->GetPointer(0) + kColourBytes * count);
        float* dstXyz = positions->GetPointer(0);
        std::uint8_t* dstRgb = colours->GetPointer(0);
        order->SetNumberOfValues(static_cast<vtkIdType>(count));
        for (std::size_t i = 0; i < count; ++i) {
            const auto from = static_cast<std::size_t>(perm[i]);
            std::memcpy(dstXyz + 3 * i, &xyz[3 * from], 3 * sizeof(float));
            std::memcpy(dstRgb + kColourBytes * i, &rgb[kColourBytes * from], kColourBytes);
            order->SetValue(static_cast<vtkIdType>(i), perm[i]);
        }
        shuffled = true;
        drawPrefix(multiples(stride));
    }

    void clear() {
        shuffled = false;
        order->Reset();
        positions->Reset();
        colours->Reset();
        verts->GetConnectivityArray32()->Reset();
        count = 0;
        drawn = 0;
        setCellEnd();
        markModified();
    }
};

}  // namespace

struct PointStreamActor::Impl {
    vtkNew<vtkAssembly> assembly;
    std::vector<std::unique_ptr<Chunk>> chunks;  // chunks[i] holds global ids from i * kChunkPoints
    std::size_t count = 0;
    std::size_t reallocations = 0;
    std::size_t budget = 0;  // 0: draw every point
    std::size_t stride = 1;  // the drawn points are the multiples of stride below count
    std::size_t drawn = 0;
    float pointSize = 2.0f;
    bool settled = false;  // settle(): no more points until clear()

    Impl() { assembly->PickableOn(); }

    // Appends k points: `write(chunk, xyz, rgb, first, n)` fills n points of the block from
    // its point `first` into the chunk's arrays.
    template <class Write>
    void append(std::size_t k, Write&& write) {
        if (settled) throw std::logic_error("PointStreamActor::append: the cloud was settled; clear() it first");
        std::size_t done = 0;
        while (done < k) {
            const std::size_t c = count / kChunkPoints;
            if (c == chunks.size()) {
                chunks.push_back(std::make_unique<Chunk>(c * kChunkPoints, c == 0 ? 0 : kChunkPoints, pointSize));
                assembly->AddPart(chunks.back()->actor);
            }
            Chunk& chunk = *chunks[c];
            const std::size_t n = std::min(k - done, kChunkPoints - chunk.count);
            const auto at = static_cast<vtkIdType>(chunk.count);
            const vtkIdType before = chunk.positions->GetSize();
            float* xyz = chunk.positions->WritePointer(3 * at, 3 * static_cast<vtkIdType>(n));  // VTK 9.1: capacity + request
            if (chunk.positions->GetSize() != before && chunk.count > 0) ++reallocations;
            std::uint8_t* rgb = chunk.colours->WritePointer(kColourComponents * at, kColourComponents * static_cast<vtkIdType>(n));
            if (xyz == nullptr || rgb == nullptr) throw std::bad_alloc();
            write(xyz, rgb, done, n);
            const std::size_t drawnBefore = chunk.drawn;
            chunk.drawRange(chunk.count, chunk.count + n, stride);
            drawn += chunk.drawn - drawnBefore;
            chunk.count += n;
            count += n;
            done += n;
            if (chunk.count == kChunkPoints) {
                drawn -= chunk.drawn;
                chunk.shuffle(stride);
                drawn += chunk.drawn;
            }
            chunk.setCellEnd();
            chunk.markModified();
        }
        fitBudget();
    }

    // Halves the drawn set in place (keeps the multiples of 2 * stride) until it fits the budget.
    void fitBudget() {
        if (budget == 0 || drawn <= budget) return;
        while (drawn > budget) {
            stride *= 2;
            drawn = 0;
            for (std::size_t c = 0; c * kChunkPoints < count; ++c) {
                chunks[c]->thin(stride);
                drawn += chunks[c]->drawn;
            }
        }
        for (std::size_t c = 0; c * kChunkPoints < count; ++c) chunks[c]->markDrawnModified();
    }

    // Rebuilds the drawn set from scratch with the smallest power-of-two stride that fits.
    void redraw() {
        stride = 1;
        if (budget != 0)
            while ((count + stride - 1) / stride > budget) stride *= 2;
        drawn = 0;
        for (auto& chunk : chunks) {
            if (chunk->shuffled) {
                chunk->drawPrefix(chunk->multiples(stride));
            } else {
                chunk->verts->GetConnectivityArray32()->Reset();
                chunk->drawn = 0;
                chunk->drawRange(0, chunk->count, stride);
                setLength(chunk->verts->GetConnectivityArray32(), chunk->drawn);
                chunk->setCellEnd();
            }
            chunk->markDrawnModified();
            drawn += chunk->drawn;
        }
    }
};

PointStreamActor::PointStreamActor() : d_(std::make_unique<Impl>()) {}
PointStreamActor::~PointStreamActor() = default;

void PointStreamActor::append(std::span<const float> xyz, std::span<const std::uint8_t> rgb) {
    if (xyz.size() % 3 != 0 || rgb.size() != xyz.size())
        throw std::invalid_argument("PointStreamActor::append: xyz and rgb must hold 3 values per point");
    d_->append(xyz.size() / 3, [&](float* dstXyz, std::uint8_t* dstRgb, std::size_t first, std::size_t n) {
        std::memcpy(dstXyz, xyz.data() + 3 * first, 3 * n * sizeof(float));
        for (std::size_t i = 0; i < n; ++i) {
            std::memcpy(dstRgb + kColourBytes * i, rgb.data() + 3 * (first + i), 3);
            dstRgb[kColourBytes * i + 3] = 255;
        }
    });
}

void PointStreamActor::append(std::span<const float> xyz, Rgb colour) {
    if (xyz.size() % 3 != 0) throw std::invalid_argument("PointStreamActor::append: xyz must hold 3 values per point");
    d_->append(xyz.size() / 3, [&](float* dstXyz, std::uint8_t* dstRgb, std::size_t first, std::size_t n) {
        std::memcpy(dstXyz, xyz.data() + 3 * first, 3 * n * sizeof(float));
        for (std::size_t i = 0; i < n; ++i) {
            dstRgb[kColourBytes * i] = colour.r;
            dstRgb[kColourBytes * i + 1] = colour.g;
            dstRgb[kColourBytes * i + 2] = colour.b;
            dstRgb[kColourBytes * i + 3] = 255;
        }
    });
}

void PointStreamActor::clear() {
    // Every chunk keeps its memory for the next scan.
    for (auto& chunk : d_->chunks) chunk->clear();
    d_->count = 0;
    d_->drawn = 0;
    d_->stride = 1;
    d_->settled = false;
}

void PointStreamActor::settle() {
    d_->settled = true;
    if (d_->count == 0) return;
    Chunk& last = *d_->chunks[(d_->count - 1) / kChunkPoints];
    if (last.shuffled) return;  // full: shuffled when it filled
    d_->drawn -= last.drawn;
    last.shuffle(d_->stride);
    d_->drawn += last.drawn;
    last.setCellEnd();
    last.markModified();
}

bool PointStreamActor::settled() const noexcept { return d_->settled; }

std::size_t PointStreamActor::size() const noexcept { return d_->count; }
std::size_t PointStreamActor::capacity() const noexcept {
    std::size_t n = 0;
    for (const auto& chunk : d_->chunks) n += chunk->capacity();
    return n;
}
std::size_t PointStreamActor::reallocations() const noexcept { return d_->reallocations; }
std::size_t PointStreamActor::chunkCount() const noexcept { return d_->chunks.size(); }

void PointStreamActor::setDisplayBudget(std::size_t maxDrawnPoints) {
    d_->budget = maxDrawnPoints;
    d_->redraw();
}
std::size_t PointStreamActor::displayBudget() const noexcept { return d_->budget; }
std::size_t PointStreamActor::drawnCount() const noexcept { return d_->drawn; }

void PointStreamActor::setPointSize(float pixels) {
    d_->pointSize = pixels;
    for (auto& chunk : d_->chunks) chunk->actor->GetProperty()->SetPointSize(pixels);
}
float PointStreamActor::pointSize() const noexcept { return d_->pointSize; }
void PointStreamActor::setVisible(bool visible) { d_->assembly->SetVisibility(visible); }
bool PointStreamActor::isVisible() const noexcept { return d_->assembly->GetVisibility() != 0; }

vtkProp3D* PointStreamActor::prop() const noexcept { return d_->assembly; }

}  // namespace lithoscan::ui
