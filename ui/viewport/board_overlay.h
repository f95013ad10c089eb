// BoardOverlay: lines and numbers drawn over the board in the top-down view (issue 15,
// "Grouping": the groups outlined and numbered, flagged ones highlighted; the lasso being
// drawn; the glass board's edge). One VTK actor holds every line (a polyline cell per outline,
// coloured per cell), and a billboard text actor per number, so a redraw after an edit costs
// the outlines' few points, never the cloud's.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "viewport/colour.h"

namespace lithoscan::ui {

class VtkViewport;

struct OverlayBox {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // board mm
    std::string text;                        // the number shown at its corner
    Rgb colour{255, 255, 255};
    float lineWidth = 1.5f;
};

class BoardOverlay {
public:
    explicit BoardOverlay(VtkViewport& view);
    ~BoardOverlay();
    BoardOverlay(const BoardOverlay&) = delete;
    BoardOverlay& operator=(const BoardOverlay&) = delete;

    void setBoard(double width, double depth);  // the glass's outline
    void setBoxes(const std::vector<OverlayBox>& boxes);
    void setLasso(const std::vector<std::array<double, 2>>& points);  // empty: none

private:
    void rebuild();
    struct Impl;
    std::unique_ptr<Impl> d_;
};

}  // namespace lithoscan::ui
