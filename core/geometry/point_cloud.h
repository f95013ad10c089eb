// PointCloud: the scanned samples every stage passes along (DESIGN.md section 2).
// Positions in millimetres as float, stored as a structure of arrays so that stages touch only
// the channels they use. Optional channels (normals, head ids, intensity, colours) are either
// absent (empty) or exactly size() long. Moving is cheap; copying is explicit through clone(),
// because an accidental copy of a ten-million-point scan costs hundreds of megabytes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross() is used by nearly every stage

#include "geometry/aabb.h"
#include "geometry/head.h"

namespace lithoscan {

using Rgb = std::array<std::uint8_t, 3>;

class PointCloud {
public:
    PointCloud() = default;
    explicit PointCloud(std::size_t n);  // n points at the origin, no optional channels
    PointCloud(PointCloud&&) noexcept = default;
    PointCloud& operator=(PointCloud&&) noexcept = default;
    ~PointCloud() = default;

    PointCloud clone() const { return PointCloud(*this); }

    std::size_t size() const noexcept { return x_.size(); }
    bool empty() const noexcept { return x_.empty(); }
    void reserve(std::size_t n);
    void resize(std::size_t n);  // optional channels that exist follow the new size
    void clear() noexcept;

    // Appends a point; existing optional channels get a neutral value (zero normal, Unknown
    // head, zero intensity, black) unless the overloads below give one.
    void addPoint(const Eigen::Vector3f& p);
    void addPoint(const Eigen::Vector3f& p, const Eigen::Vector3f& normal);

    Eigen::Vector3f position(std::size_t i) const noexcept { return {x_[i], y_[i], z_[i]}; }
    void setPosition(std::size_t i, const Eigen::Vector3f& p) noexcept {
        x_[i] = p.x(); y_[i] = p.y(); z_[i] = p.z();
    }
    std::vector<float>& xs() noexcept { return x_; }
    std::vector<float>& ys() noexcept { return y_; }
    std::vector<float>& zs() noexcept { return z_; }
    const std::vector<float>& xs() const noexcept { return x_; }
    const std::vector<float>& ys() const noexcept { return y_; }
    const std::vector<float>& zs() const noexcept { return z_; }

    bool hasNormals() const noexcept { return normalsOn_; }
    void enableNormals();  // zero normals where there were none
    void dropNormals() noexcept;
    Eigen::Vector3f normal(std::size_t i) const noexcept { return {nx_[i], ny_[i], nz_[i]}; }
    void setNormal(std::size_t i, const Eigen::Vector3f& n) noexcept {
        nx_[i] = n.x(); ny_[i] = n.y(); nz_[i] = n.z();
    }
    std::vector<float>& nxs() noexcept { return nx_; }
    std::vector<float>& nys() noexcept { return ny_; }
    std::vector<float>& nzs() noexcept { return nz_; }
    const std::vector<float>& nxs() const noexcept { return nx_; }
    const std::vector<float>& nys() const noexcept { return ny_; }
    const std::vector<float>& nzs() const noexcept { return nz_; }

    bool hasHeads() const noexcept { return headsOn_; }
    void enableHeads(Head fill = Head::Unknown);
    Head head(std::size_t i) const noexcept { return headsOn_ ? heads_[i] : Head::Unknown; }
    void setHead(std::size_t i, Head h) noexcept { heads_[i] = h; }
    std::vector<Head>& heads() noexcept { return heads_; }
    const std::vector<Head>& heads() const noexcept { return heads_; }

    bool hasIntensity() const noexcept { return intensityOn_; }
    void enableIntensity();
    std::vector<float>& intensity() noexcept { return intensity_; }
    const std::vector<float>& intensity() const noexcept { return intensity_; }

    bool hasColors() const noexcept { return colorsOn_; }
    void enableColors();
    std::vector<Rgb>& colors() noexcept { return colors_; }
    const std::vector<Rgb>& colors() const noexcept { return colors_; }

    Aabb bounds() const noexcept;

    // Appends another cloud. A channel present in only one of the two is kept and padded with
    // neutral values, so no information is dropped.
    void append(const PointCloud& other);
    // The points at the given indices, in that order, with all channels.
    PointCloud select(std::span<const std::uint32_t> indices) const;

private:
    PointCloud(const PointCloud&) = default;
    PointCloud& operator=(const PointCloud&) = default;

    std::vector<float> x_, y_, z_;
    std::vector<float> nx_, ny_, nz_;
    std::vector<Head> heads_;
    std::vector<float> intensity_;
    std::vector<Rgb> colors_;
    // Which optional channels the cloud carries. A channel is switched on with enable*() and
    // is then size() long; code that writes the vectors directly must keep it so.
    bool normalsOn_ = false, headsOn_ = false, intensityOn_ = false, colorsOn_ = false;
};

}  // namespace lithoscan
