// PointStreamActor: a point cloud that grows while a scan runs, drawn as one VTK actor.
//
// Blocks of points (a sensor head's profiles turned into board points) are appended in place
// to one vtkPolyData: float positions (vtkPoints), RGB colours (vtkUnsignedCharArray, drawn as
// direct scalars, unlit) and one poly-vertex cell whose connectivity grows with the points.
// The arrays grow geometrically (VTK 9.1's Resize allocates the old capacity plus the request,
// so at least doubling), so a block costs its own size, never a copy of the cloud, and
// Modified() is called once per block (issue 15, "Viewport": no per-point actors, no rebuilding
// the whole cloud for each block). An optional display budget draws a regular subset of a
// cloud too large to draw at an interactive rate; the data keep every point. Not a QObject: the owner calls VtkViewport::render() when
// it wants the new points on screen, usually once per frame's worth of blocks.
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

    std::size_t size() const noexcept;           // points appended since the last clear()
    std::size_t capacity() const noexcept;       // points the arrays hold without reallocating
    std::size_t reallocations() const noexcept;  // times the position array grew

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

    vtkActor* actor() const noexcept;
    vtkPolyData* polyData() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> d_;
};

}  // namespace lithoscan::ui
