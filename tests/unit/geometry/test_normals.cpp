#include "geometry/normals.h"

#include <gtest/gtest.h>

#include "analytic_shapes.h"

#include <cmath>
#include <numbers>
#include <random>

using namespace lithoscan;

namespace {

PointCloud sphere(std::size_t n, float radius, std::vector<Eigen::Vector3f>& truth) {
    return test::fibonacciSphere(n, radius, &truth);
}

PointCloud lens(float edgeAngleDeg, float radius, float spacing, std::vector<Eigen::Vector3f>& truth) {
    return test::lens(edgeAngleDeg, radius, test::lensPointsPerSide(edgeAngleDeg, radius, spacing), truth, 0.f, 1, 1.0);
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
