// The pages' shared layout (page_layout.h).
#include "pages/page_layout.h"

#include <QHBoxLayout>
#include <QSplitter>

namespace lithoscan::ui {

void placeSideBySide(QWidget& page, QWidget* first, QWidget* second, const QWidget* view) {
    auto* split = new QSplitter(&page);
    split->addWidget(first);
    split->addWidget(second);
    split->setStretchFactor(first == view ? 0 : 1, 1);
    auto* layout = new QHBoxLayout(&page);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(split);
}

}  // namespace lithoscan::ui
