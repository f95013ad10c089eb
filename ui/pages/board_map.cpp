// The board map (board_map.h).
#include "pages/board_map.h"

#include <QMouseEvent>
#include <QPainter>

#include <algorithm>

namespace lithoscan::ui {

namespace {
constexpr double kWidth = 1050, kDepth = 550;
}

BoardMap::BoardMap(QWidget* parent) : QWidget(parent) {
    setMinimumSize(240, 130);
    setToolTip(tr("Drag a rectangle on the board to choose the part to scan."));
    setCursor(Qt::CrossCursor);
}

void BoardMap::setRegion(const acq::ScanRegion& region) {
    region_ = region;
    update();
}

void BoardMap::setFootprints(std::vector<QPolygonF> footprints) {
    footprints_ = std::move(footprints);
    update();
}

QRectF BoardMap::boardRect() const {
    const double s = std::min((width() - 8) / kWidth, (height() - 8) / kDepth);
    const double w = kWidth * s, h = kDepth * s;
    return {(width() - w) / 2, (height() - h) / 2, w, h};
}

QPointF BoardMap::toBoard(QPointF p) const {
    const QRectF r = boardRect();
    return {std::clamp((p.x() - r.left()) / r.width() * kWidth, 0.0, kWidth),
            std::clamp((r.bottom() - p.y()) / r.height() * kDepth, 0.0, kDepth)};
}

QPointF BoardMap::toWidget(QPointF b) const {
    const QRectF r = boardRect();
    return {r.left() + b.x() / kWidth * r.width(), r.bottom() - b.y() / kDepth * r.height()};
}

void BoardMap::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    const QRectF board = boardRect();
    p.fillRect(board, QColor(205, 225, 235));
    p.setPen(QPen(QColor(90, 110, 130), 1));
    p.drawRect(board);
    p.setBrush(QColor(150, 120, 90));
    p.setPen(Qt::NoPen);
    for (const QPolygonF& f : footprints_) {
        QPolygonF w;
        for (const QPointF& q : f) w << toWidget(q);
        p.drawPolygon(w);
    }
    const QRectF region(toWidget({region_.x0, region_.y1}), toWidget({region_.x1, region_.y0}));
    p.setBrush(QColor(255, 200, 0, 60));
    p.setPen(QPen(QColor(220, 140, 0), 2));
    p.drawRect(region);
    p.setPen(palette().color(QPalette::WindowText));
    p.drawText(rect().adjusted(4, 2, -4, -2), Qt::AlignBottom | Qt::AlignRight,
               tr("%1 x %2 mm").arg(region_.x1 - region_.x0, 0, 'f', 0).arg(region_.y1 - region_.y0, 0, 'f', 0));
}

void BoardMap::mousePressEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton) return;
    dragging_ = true;
    dragStart_ = toBoard(event->position());
}

void BoardMap::mouseMoveEvent(QMouseEvent* event) {
    if (!dragging_) return;
    const QPointF b = toBoard(event->position());
    region_ = {std::min(b.x(), dragStart_.x()), std::min(b.y(), dragStart_.y()), std::max(b.x(), dragStart_.x()),
               std::max(b.y(), dragStart_.y())};
    update();
}

void BoardMap::mouseReleaseEvent(QMouseEvent* event) {
    if (!dragging_ || event->button() != Qt::LeftButton) return;
    dragging_ = false;
    if (region_.x1 - region_.x0 < 5 || region_.y1 - region_.y0 < 5) region_ = {0, 0, kWidth, kDepth};  // a click: the whole board
    update();
    emit regionChanged(region_);
}

}  // namespace lithoscan::ui
