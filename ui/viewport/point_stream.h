// PointStreamActor: a point cloud that grows while a scan runs, drawn as one VTK actor.
//
// Blocks of points (a sensor head's profiles turned into board points) are appended in place
// to chunks of at most 131072 points, each its own vtkPolyData and actor: float positions
// (vtkPoints), RGB colours (vtkUnsignedCharArray, drawn as direct scalars, unlit) and one
// poly-vertex cell whose connectivity grows with the points. A block costs its own size, never
// a copy of the cloud, and only the chunks a block reaches are Modified(), so the next frame
// uploads those chunks to OpenGL and not the whole cloud (issue 15, "Viewport": one actor of
// 10 M points re-uploaded 160 MB per block, 4-10 s a frame on llvmpipe). The first chunk grows
// geometrically (a small cloud stays small); later chunks are allocated whole. The chunks'
// actors are the parts of one vtkAssembly, which is what VtkViewport adds and picks from.
//
// An optional display budget draws a regular subset of a cloud too large to draw at an
// interactive rate; the data keep every point. A full chunk stores its points in a fixed
// pseudo-random order and draws a prefix of them (as many as the stride would): a uniform
// sample in a compact index range, which is what Mesa's llvmpipe needs to draw few points
// cheaply (it shades every vertex between the lowest and the highest index drawn). VtkViewport's
// point budget (a bound on the points drawn per frame over every cloud in the view) shortens
// these prefixes further. Not a QObject: the owner calls
// VtkViewport::render() when it wants the new points on screen (the viewport coalesces them
// into at most one frame per frame interval).
//
// VTK types stay in the .cpp (pimpl); vtkProp3D is only forward-declared, for VtkViewport.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "viewport/colour.h"

class vtkProp3D;

namespace lithoscan::ui {

class PointStreamActor {
public:
    PointStreamActor();
    ~PointStreamActor();
    PointStreamActor(const PointStreamActor&) = delete;
    PointStreamActor& operator=(const PointStreamActor&) = delete;

    // Appends xyz.size() / 3 points with their colours (rgb.size() == xyz.size()). Throws
    // std::invalid_argument when the sizes disagree.
    void append(std::span<const float> xyz, std::span<const std::uint8_t> rgb);
    // Appends points that all take one colour, e.g. headColour(head).
    void append(std::span<const float> xyz, Rgb colour);
    void append(std::span<const float> xyz, Head head) { append(xyz, headColour(head)); }

    // Removes every point; keeps the allocated capacity for the next scan.
    void clear();

    // For a cloud that is complete (the grouping's board, an artifact's cloud): the last, partly
    // filled chunk stores its points in the random order of a full one, so that a viewport's
    // point budget thins it evenly. Its prefix in arrival order would be the first rows scanned:
    // a tool cut in half on the screen. append() after it throws std::logic_error until clear().
    void settle();
    bool settled() const noexcept;

    std::size_t size() const noexcept;           // points appended since the last clear()
    std::size_t capacity() const noexcept;       // points the chunks hold without reallocating
    std::size_t reallocations() const noexcept;  // times points held were copied to a larger array
    std::size_t chunkCount() const noexcept;     // chunks (actors) holding points or room for them

    // At most this many points are drawn (0, the default: all). Past the budget every 2nd, 4th,
    // ... point is drawn, so the frame time stays bounded on software OpenGL (Mesa llvmpipe
    // draws about a million points a second on two cores); every point stays in the data.
    // Halving the drawn set is done in place, so the cost per block stays its own size.
    void setDisplayBudget(std::size_t maxDrawnPoints);
    std::size_t displayBudget() const noexcept;
    std::size_t drawnCount() const noexcept;  // points in the drawn set

    void setPointSize(float pixels);
    float pointSize() const noexcept;
    void setVisible(bool visible);
    bool isVisible() const noexcept;

    // The assembly of the chunks' actors. A picked chunk's vtkPolyData carries the global id of
    // its first point in the field array kIdBaseArray and, once shuffled, the arrival of each
    // stored point in kOrderArray (VtkViewport::pickPoint maps a pick through them).
    vtkProp3D* prop() const noexcept;
    static constexpr const char* kIdBaseArray = "lithoscan point id base";
    static constexpr const char* kOrderArray = "lithoscan point order";
    static constexpr std::size_t kChunkPoints = std::size_t{1} << 17;

private:
    struct Impl;
    std::unique_ptr<Impl> d_;
};

}  // namespace lithoscan::ui
