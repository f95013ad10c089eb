// The first view of an artifact (oblique_view.h).
#include "pages/oblique_view.h"

#include <vtkCamera.h>
#include <vtkRenderer.h>

#include "viewport/vtk_viewport.h"

namespace lithoscan::ui {

void obliqueView(VtkViewport& view) {
    view.setStandardView(StandardView::Front);
    vtkCamera* camera = view.renderer()->GetActiveCamera();
    camera->Elevation(50);
    camera->OrthogonalizeViewUp();
    camera->Azimuth(30);
    view.resetCamera();
}

}  // namespace lithoscan::ui
