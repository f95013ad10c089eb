#include "geometry/point_cloud.h"

namespace lithoscan {

PointCloud::PointCloud(std::size_t n) : x_(n, 0.f), y_(n, 0.f), z_(n, 0.f) {}

void PointCloud::reserve(std::size_t n) {
    x_.reserve(n); y_.reserve(n); z_.reserve(n);
    if (hasNormals()) { nx_.reserve(n); ny_.reserve(n); nz_.reserve(n); }
    if (hasHeads()) heads_.reserve(n);
    if (hasIntensity()) intensity_.reserve(n);
    if (hasColors()) colors_.reserve(n);
}

void PointCloud::resize(std::size_t n) {
    const bool normals = hasNormals(), heads = hasHeads(), intensity = hasIntensity(), colors = hasColors();
    x_.resize(n, 0.f); y_.resize(n, 0.f); z_.resize(n, 0.f);
    if (normals) { nx_.resize(n, 0.f); ny_.resize(n, 0.f); nz_.resize(n, 0.f); }
    if (heads) heads_.resize(n, Head::Unknown);
    if (intensity) intensity_.resize(n, 0.f);
    if (colors) colors_.resize(n, Rgb{0, 0, 0});
}

void PointCloud::clear() noexcept {
    x_.clear(); y_.clear(); z_.clear(); nx_.clear(); ny_.clear(); nz_.clear();
    heads_.clear(); intensity_.clear(); colors_.clear();
}

void PointCloud::addPoint(const Eigen::Vector3f& p) {
    const bool normals = hasNormals(), heads = hasHeads(), intensity = hasIntensity(), colors = hasColors();
    x_.push_back(p.x()); y_.push_back(p.y()); z_.push_back(p.z());
    if (normals) { nx_.push_back(0.f); ny_.push_back(0.f); nz_.push_back(0.f); }
    if (heads) heads_.push_back(Head::Unknown);
    if (intensity) intensity_.push_back(0.f);
    if (colors) colors_.push_back(Rgb{0, 0, 0});
}

void PointCloud::addPoint(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) {
    if (!hasNormals()) enableNormals();
    addPoint(p);
    setNormal(size() - 1, normal);
}

void PointCloud::enableNormals() {
    normalsOn_ = true;
    if (nx_.size() != size()) { nx_.assign(size(), 0.f); ny_.assign(size(), 0.f); nz_.assign(size(), 0.f); }
}

void PointCloud::dropNormals() noexcept {
    normalsOn_ = false;
    nx_.clear(); ny_.clear(); nz_.clear();
    nx_.shrink_to_fit(); ny_.shrink_to_fit(); nz_.shrink_to_fit();
}

void PointCloud::enableHeads(Head fill) {
    headsOn_ = true;
    if (heads_.size() != size()) heads_.assign(size(), fill);
}

void PointCloud::enableIntensity() {
    intensityOn_ = true;
    if (intensity_.size() != size()) intensity_.assign(size(), 0.f);
}

void PointCloud::enableColors() {
    colorsOn_ = true;
    if (colors_.size() != size()) colors_.assign(size(), Rgb{0, 0, 0});
}

Aabb PointCloud::bounds() const noexcept {
    Aabb box;
    for (std::size_t i = 0; i < size(); ++i) box.extend(position(i));
    return box;
}

void PointCloud::append(const PointCloud& o) {
    const std::size_t n0 = size();
    const std::size_t n = n0 + o.size();
    const bool normals = hasNormals() || o.hasNormals();
    const bool heads = hasHeads() || o.hasHeads();
    const bool intensity = hasIntensity() || o.hasIntensity();
    const bool colors = hasColors() || o.hasColors();
    x_.insert(x_.end(), o.x_.begin(), o.x_.end());
    y_.insert(y_.end(), o.y_.begin(), o.y_.end());
    z_.insert(z_.end(), o.z_.begin(), o.z_.end());
    auto merge = [&](auto& mine, const auto& theirs, auto neutral, bool on) {
        if (!on) return;
        mine.resize(n0, neutral);
        if (theirs.size() != o.size()) mine.resize(n, neutral);
        else mine.insert(mine.end(), theirs.begin(), theirs.end());
    };
    merge(nx_, o.nx_, 0.f, normals);
    merge(ny_, o.ny_, 0.f, normals);
    merge(nz_, o.nz_, 0.f, normals);
    merge(heads_, o.heads_, Head::Unknown, heads);
    merge(intensity_, o.intensity_, 0.f, intensity);
    merge(colors_, o.colors_, Rgb{0, 0, 0}, colors);
    normalsOn_ = normals; headsOn_ = heads; intensityOn_ = intensity; colorsOn_ = colors;
}

PointCloud PointCloud::select(std::span<const std::uint32_t> idx) const {
    PointCloud out;
    out.normalsOn_ = hasNormals(); out.headsOn_ = hasHeads();
    out.intensityOn_ = hasIntensity(); out.colorsOn_ = hasColors();
    const std::size_t n = idx.size();
    out.x_.resize(n); out.y_.resize(n); out.z_.resize(n);
    for (std::size_t k = 0; k < n; ++k) { out.x_[k] = x_[idx[k]]; out.y_[k] = y_[idx[k]]; out.z_[k] = z_[idx[k]]; }
    auto pick = [&](auto& dst, const auto& src) {
        if (src.empty()) return;
        dst.resize(n);
        for (std::size_t k = 0; k < n; ++k) dst[k] = src[idx[k]];
    };
    pick(out.nx_, nx_); pick(out.ny_, ny_); pick(out.nz_, nz_);
    pick(out.heads_, heads_); pick(out.intensity_, intensity_); pick(out.colors_, colors_);
    return out;
}

}  // namespace lithoscan
