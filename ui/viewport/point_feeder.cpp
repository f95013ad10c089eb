// PointFeeder: a cloud appended a slice per tick (see point_feeder.h).
#include "viewport/point_feeder.h"

#include <algorithm>
#include <memory>
#include <utility>
#include <span>
#include <stdexcept>

#include "viewport/point_stream.h"
#include "viewport/vtk_viewport.h"

namespace lithoscan::ui {

PointFeeder::PointFeeder(PointStreamActor& cloud, VtkViewport& view, QObject* parent) : QObject(parent), cloud_(cloud), view_(view) {
    timer_.setInterval(kTickMs);
    connect(&timer_, &QTimer::timeout, this, &PointFeeder::appendSlice);
}

void PointFeeder::feed(std::size_t count, Fill fill) {
    stop();
    cloud_.clear();
    fill_ = std::move(fill);
    count_ = fill_ ? count : 0;
    appendSlice();
    if (feeding()) timer_.start();
}

void PointFeeder::feed(std::vector<float> xyz, std::vector<std::uint8_t> rgb) {
    if (xyz.size() % 3 != 0 || rgb.size() != xyz.size()) throw std::invalid_argument("PointFeeder: xyz and rgb must be 3 values a point each");
    auto points = std::make_shared<const std::pair<std::vector<float>, std::vector<std::uint8_t>>>(std::move(xyz), std::move(rgb));
    const std::size_t n = points->first.size() / 3;
    feed(n, [points](std::size_t first, std::size_t k, float* dstXyz, std::uint8_t* dstRgb) {
        std::copy_n(points->first.begin() + static_cast<std::ptrdiff_t>(3 * first), 3 * k, dstXyz);
        std::copy_n(points->second.begin() + static_cast<std::ptrdiff_t>(3 * first), 3 * k, dstRgb);
    });
}

void PointFeeder::stop() {
    timer_.stop();
    fill_ = {};
    count_ = 0;
    next_ = 0;
}

void PointFeeder::appendSlice() {
    const std::size_t n = std::min(slice_, count() - next_);
    if (n > 0) {
        xyz_.resize(3 * n);
        rgb_.resize(3 * n);
        fill_(next_, n, xyz_.data(), rgb_.data());
        cloud_.append(xyz_, rgb_);
        next_ += n;
        view_.render();
    }
    if (!feeding()) {
        timer_.stop();
        fill_ = {};
        count_ = 0;
        next_ = 0;
        xyz_ = {};
        rgb_ = {};
        emit finished();
    }
}

}  // namespace lithoscan::ui
