// The viewport's trackball and top-down interactor styles (see interaction_styles.h).
#include "viewport/interaction_styles.h"

#include <vtkCallbackCommand.h>
#include <vtkObjectFactory.h>
#include <vtkRenderWindowInteractor.h>

namespace lithoscan::ui::detail {

vtkStandardNewMacro(TrackballStyle);
vtkStandardNewMacro(TopDownStyle);

void TrackballStyle::OnChar() {
    if (this->Interactor == nullptr) return;
    const char key = this->Interactor->GetKeyCode();
    if (key == 'r' || key == 'R') vtkInteractorStyleTrackballCamera::OnChar();
}

void TopDownStyle::OnLeftButtonDown() {
    const int* pos = this->Interactor->GetEventPosition();
    this->FindPokedRenderer(pos[0], pos[1]);
    if (this->CurrentRenderer == nullptr) return;
    this->GrabFocus(this->EventCallbackCommand);
    this->StartPan();  // the base class's OnLeftButtonUp ends it
}

}  // namespace lithoscan::ui::detail
