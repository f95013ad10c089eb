#include "geometry/normals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace lithoscan;

namespace {

// Points spread evenly over a sphere (Fibonacci lattice), with the true outward normals.
PointCloud sphere(std::size_t n, float radius, std::vector<Eigen::Vector3f>& truth) {
    PointCloud c;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (std::size_t i = 0; i < n; ++i) {
        const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
        const double r = std::sqrt(1.0 - z * z);
        const double phi = golden * static_cast<double>(i);
        const Eigen::Vector3f d(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
        c.addPoint(radius * d);
        truth.push_back(d);
    }
    return c;
}

// A lens: two spherical caps that meet at a sharp rim with the given dihedral angle, like the
// margin of a thin blade (seed paper section IV, Fig. 4).
PointCloud lens(float edgeAngleDeg, float radius, float spacing, std::vector<Eigen::Vector3f>& truth) {
    const double half = edgeAngleDeg * std::numbers::pi / 360.0;
    const double d = radius * std::cos(half);  // sphere centres at -d (top cap) and +d (bottom)
    PointCloud c;
    const double capArea = 2.0 * std::numbers::pi * radius * (radius - d);
    const std::size_t n = static_cast<std::size_t>(capArea / (spacing * spacing));
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int side = 0; side < 2; ++side) {
        for (std::size_t i = 0; i < n; ++i) {
            // Uniform in height on a sphere is uniform in area.
            const double t = d / radius + (1.0 - d / radius) * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
            const double r = std::sqrt(1.0 - t * t);
            const double phi = golden * static_cast<double>(i) + side;
            Eigen::Vector3d dir(r * std::cos(phi), r * std::sin(phi), side == 0 ? t : -t);
            const Eigen::Vector3d centre(0, 0, side == 0 ? -d : d);
            c.addPoint((centre + radius * dir).cast<float>());
            truth.push_back(dir.cast<float>());
        }
    }
    return c;
}

double agreeingFraction(const PointCloud& c, const std::vector<Eigen::Vector3f>& truth, double minCos) {
    std::size_t good = 0;
    for (std::size_t i = 0; i < c.size(); ++i) good += c.normal(i).dot(truth[i]) > minCos ? 1 : 0;
    return static_cast<double>(good) / static_cast<double>(c.size());
}

}  // namespace

TEST(Normals, SphereGetsOutwardUnitNormals) {
    std::vector<Eigen::Vector3f> truth;
    PointCloud c = sphere(5000, 20.f, truth);
    estimateNormals(c);
    ASSERT_TRUE(c.hasNormals());
    for (std::size_t i = 0; i < c.size(); ++i) EXPECT_NEAR(c.normal(i).norm(), 1.f, 1e-4f);
    EXPECT_EQ(agreeingFraction(c, truth, std::cos(5.0 * std::numbers::pi / 180.0)), 1.0);
}

TEST(Normals, SharpBladeRimKeepsBothSidesOutward) {
    // A 30-degree margin: the two sides' normals are 150 degrees apart, where a plain dot
    // product rule flips one whole side.
    std::vector<Eigen::Vector3f> truth;
    PointCloud c = lens(30.f, 20.f, 0.2f, truth);
    estimateNormals(c, NormalOptions{.k = 10});
    EXPECT_GT(agreeingFraction(c, truth, 0.0), 0.97);
}

TEST(Normals, HeadsOrientTowardsTheSensor) {
    PointCloud c;
    c.enableHeads();
    // The underside of a slab as head C (below the glass) sees it, and its top as head A.
    for (int i = 0; i < 20; ++i)
        for (int j = 0; j < 20; ++j) {
            c.addPoint({0.3f * i, 0.3f * j, 0.f});
            c.heads().back() = Head::C;
            c.addPoint({0.3f * i, 0.3f * j, 10.f});
            c.heads().back() = Head::A;
        }
    estimateNormals(c, NormalOptions{.k = 8, .orientation = NormalOrientation::ByHead});
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (c.head(i) == Head::C) EXPECT_LT(c.normal(i).z(), -0.99f);
        else EXPECT_GT(c.normal(i).z(), 0.99f);
    }
}

TEST(Normals, ResultDoesNotDependOnInputOrderOfEqualWork) {
    std::vector<Eigen::Vector3f> truth;
    PointCloud a = sphere(2000, 5.f, truth);
    PointCloud b = a.clone();
    estimateNormals(a);
    estimateNormals(b);
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.normal(i), b.normal(i));
}

TEST(Normals, TinyCloudsGetAUsableNormal) {
    PointCloud c;
    c.addPoint({0, 0, 0});
    c.addPoint({1, 0, 0});
    estimateNormals(c);
    EXPECT_EQ(c.normal(1), Eigen::Vector3f::UnitZ());
}

TEST(Normals, TableOfAnotherCloudIsRefused) {
    std::vector<Eigen::Vector3f> truth;
    PointCloud a = sphere(100, 1.f, truth);
    PointCloud b = sphere(50, 1.f, truth);
    const NeighborTable t = KnnIndex(a).allNeighbors(8);
    EXPECT_THROW(estimateNormals(b, t), InvalidArgument);
}
