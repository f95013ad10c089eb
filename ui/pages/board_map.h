// BoardMap: the 1050 x 550 mm glass board drawn to scale, on which the curator drags the
// rectangle to scan (issue 15, "Scan session": pick the region on a map of the board). The
// demo board's tools are drawn as their footprints, so the region can be fitted to them.
#pragma once

#include <vector>

#include <QPolygonF>
#include <QWidget>

#include "acquisition/scan_plan.h"

namespace lithoscan::ui {

class BoardMap : public QWidget {
    Q_OBJECT

public:
    explicit BoardMap(QWidget* parent = nullptr);
    void setRegion(const acq::ScanRegion& region);
    acq::ScanRegion region() const { return region_; }
    void setFootprints(std::vector<QPolygonF> footprints);  // board mm
    QSize sizeHint() const override { return {320, 170}; }

signals:
    void regionChanged(const acq::ScanRegion& region);

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;

private:
    QRectF boardRect() const;        // where the board is drawn (widget pixels)
    QPointF toBoard(QPointF) const;  // widget pixel -> board mm (y up)
    QPointF toWidget(QPointF) const;
    acq::ScanRegion region_{0, 0, 1050, 550};
    std::vector<QPolygonF> footprints_;
    QPointF dragStart_;
    bool dragging_ = false;
};

}  // namespace lithoscan::ui
