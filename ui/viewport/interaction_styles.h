// The viewport's two ways of moving the camera with the mouse (internal to the viewport; it
// includes VTK). Trackball: VTK's trackball camera (left rotate, middle/shift-left pan, right
// and wheel zoom), with VTK's one-letter keys cut down to 'r' (reset the camera): the others
// would exit, switch to stereo or turn every actor to wireframe behind the application's back.
// TopDown: the board seen from above, a 2D map: left and middle drag pan, right drag and the
// wheel zoom, nothing rotates the camera away from looking down -z.
#pragma once

#include <vtkInteractorStyleTrackballCamera.h>

namespace lithoscan::ui::detail {

class TrackballStyle : public vtkInteractorStyleTrackballCamera {
public:
    static TrackballStyle* New();
    vtkTypeMacro(TrackballStyle, vtkInteractorStyleTrackballCamera) void OnChar() override;
};

class TopDownStyle : public TrackballStyle {
public:
    static TopDownStyle* New();
    vtkTypeMacro(TopDownStyle, TrackballStyle) void OnLeftButtonDown() override;
};

}  // namespace lithoscan::ui::detail
