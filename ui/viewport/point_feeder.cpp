// PointFeeder: a cloud appended a slice per tick (see point_feeder.h).
#include "viewport/point_feeder.h"

#include <algorithm>
#include <span>
#include <stdexcept>

#include "viewport/point_stream.h"
#include "viewport/vtk_viewport.h"

namespace lithoscan::ui {

PointFeeder::PointFeeder(PointStreamActor& cloud, VtkViewport& view, QObject* parent) : QObject(parent), cloud_(cloud), view_(view) {
    timer_.setInterval(kTickMs);
    connect(&timer_, &QTimer::timeout, this, &PointFeeder::appendSlice);
}

void PointFeeder::feed(std::vector<float> xyz, std::vector<std::uint8_t> rgb) {
    if (xyz.size() % 3 != 0 || rgb.size() != xyz.size()) throw std::invalid_argument("PointFeeder: xyz and rgb must be 3 values a point each");
    stop();
    cloud_.clear();
    xyz_ = std::move(xyz);
    rgb_ = std::move(rgb);
    next_ = 0;
    appendSlice();
    if (feeding()) timer_.start();
}

void PointFeeder::stop() {
    timer_.stop();
    xyz_.clear();
    rgb_.clear();
    next_ = 0;
}

void PointFeeder::appendSlice() {
    const std::size_t n = std::min(slice_, count() - next_);
    if (n > 0) {
        cloud_.append(std::span<const float>(xyz_).subspan(3 * next_, 3 * n), std::span<const std::uint8_t>(rgb_).subspan(3 * next_, 3 * n));
        next_ += n;
        view_.render();
    }
    if (!feeding()) {
        timer_.stop();
        xyz_ = {};
        rgb_ = {};
        next_ = 0;
        emit finished();
    }
}

}  // namespace lithoscan::ui
