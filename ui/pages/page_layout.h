// The layout every page with a 3D view shares: the view and its panel side by side in a
// splitter that fills the page, the view taking the room the panel leaves.
#pragma once

class QWidget;

namespace lithoscan::ui {

// Lays `first` and `second` out side by side in `page`; the one that is `view` stretches.
void placeSideBySide(QWidget& page, QWidget* first, QWidget* second, const QWidget* view);

}  // namespace lithoscan::ui
