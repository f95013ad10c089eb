// The first view of an artifact: from the front and 50 degrees above, turned by 30 degrees, so
// that both its upper face (the artifact frame's z is its thickness) and its edge show, with
// the light from the camera bringing out the scars' relief. A top view of a flake is flat.
#pragma once

namespace lithoscan::ui {

class VtkViewport;
void obliqueView(VtkViewport& view);

}  // namespace lithoscan::ui
