// Lines and numbers over the board (board_overlay.h).
#include "viewport/board_overlay.h"

#include <vtkActor.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkSmartPointer.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include "viewport/vtk_viewport.h"

namespace lithoscan::ui {

struct BoardOverlay::Impl {
    VtkViewport& view;
    vtkNew<vtkPolyData> lines;
    vtkNew<vtkPolyDataMapper> mapper;
    vtkNew<vtkActor> actor;
    std::vector<vtkSmartPointer<vtkBillboardTextActor3D>> texts;
    double width = 0, depth = 0;
    std::vector<OverlayBox> boxes;
    std::vector<std::array<double, 2>> lasso;
    explicit Impl(VtkViewport& v) : view(v) {}
};

BoardOverlay::BoardOverlay(VtkViewport& view) : d_(std::make_unique<Impl>(view)) {
    d_->mapper->SetInputData(d_->lines);
    d_->mapper->SetScalarModeToUseCellData();
    d_->mapper->SetColorModeToDirectScalars();
    d_->actor->SetMapper(d_->mapper);
    d_->actor->GetProperty()->SetLighting(false);
    d_->actor->GetProperty()->SetLineWidth(1.5f);
    d_->actor->SetPickable(false);
    view.addProp(d_->actor);
}

BoardOverlay::~BoardOverlay() {
    d_->view.removeProp(d_->actor);
    for (auto& t : d_->texts) d_->view.removeProp(t);
}

void BoardOverlay::setBoard(double width, double depth) {
    d_->width = width;
    d_->depth = depth;
    rebuild();
}

void BoardOverlay::setBoxes(const std::vector<OverlayBox>& boxes) {
    d_->boxes = boxes;
    rebuild();
}

void BoardOverlay::setLasso(const std::vector<std::array<double, 2>>& points) {
    d_->lasso = points;
    rebuild();
}

void BoardOverlay::rebuild() {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> cells;
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetNumberOfComponents(3);
    constexpr double kLift = 0.5;  // mm above the glass, so lines are not hidden by it
    auto addLoop = [&](const std::vector<std::array<double, 2>>& corners, Rgb c, bool closed) {
        if (corners.size() < 2) return;
        const vtkIdType first = points->GetNumberOfPoints();
        for (const auto& p : corners) points->InsertNextPoint(p[0], p[1], kLift);
        const vtkIdType n = static_cast<vtkIdType>(corners.size());
        cells->InsertNextCell(n + (closed ? 1 : 0));
        for (vtkIdType k = 0; k < n; ++k) cells->InsertCellPoint(first + k);
        if (closed) cells->InsertCellPoint(first);
        const unsigned char rgb[3] = {c.r, c.g, c.b};
        colours->InsertNextTypedTuple(rgb);
    };
    if (d_->width > 0) addLoop({{0, 0}, {d_->width, 0}, {d_->width, d_->depth}, {0, d_->depth}}, Rgb{120, 140, 160}, true);
    for (const OverlayBox& b : d_->boxes) addLoop({{b.x0, b.y0}, {b.x1, b.y0}, {b.x1, b.y1}, {b.x0, b.y1}}, b.colour, true);
    addLoop(d_->lasso, Rgb{255, 230, 0}, false);
    d_->lines->SetPoints(points);
    d_->lines->SetLines(cells);
    d_->lines->GetCellData()->SetScalars(colours);
    d_->lines->Modified();

    // The labels' actors are kept from one rebuild to the next: an actor renders its text into a
    // texture again only when its text or colour changes, so a selection or a lasso stroke
    // (a rebuild per mouse move) costs no text rendering.
    std::size_t used = 0;
    for (const OverlayBox& b : d_->boxes) {
        if (b.text.empty()) continue;
        if (used == d_->texts.size()) {
            auto t = vtkSmartPointer<vtkBillboardTextActor3D>::New();
            t->GetTextProperty()->SetFontSize(16);
            t->GetTextProperty()->SetBold(true);
            t->SetPickable(false);
            d_->texts.push_back(t);
            d_->view.addProp(t);
        }
        vtkBillboardTextActor3D* t = d_->texts[used++];
        t->SetInput(b.text.c_str());
        t->SetPosition(b.x0, b.y1 + 2.0, kLift);
        t->GetTextProperty()->SetColor(b.colour.r / 255.0, b.colour.g / 255.0, b.colour.b / 255.0);
    }
    while (d_->texts.size() > used) {
        d_->view.removeProp(d_->texts.back());
        d_->texts.pop_back();
    }
    d_->view.render();
}

}  // namespace lithoscan::ui
