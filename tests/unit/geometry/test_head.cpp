#include "geometry/head.h"

#include <gtest/gtest.h>

using namespace lithoscan;

TEST(Head, LettersRoundTrip) {
    for (int i = 0; i < kHeadCount; ++i) {
        const Head h = headFromIndex(i);
        EXPECT_EQ(headFromLetter(headLetter(h)), h);
    }
    EXPECT_EQ(headFromLetter('c'), Head::C);
    EXPECT_FALSE(headFromLetter('E').has_value());
    EXPECT_EQ(headFromIndex(7), Head::Unknown);
}

TEST(Head, AandBLookDownCandDLookUpAtOppositeTilts) {
    for (Head h : {Head::A, Head::B, Head::C, Head::D}) EXPECT_NEAR(headViewDirection(h).norm(), 1.f, 1e-6f);
    EXPECT_GT(headViewDirection(Head::A).z(), 0.f);
    EXPECT_GT(headViewDirection(Head::B).z(), 0.f);
    EXPECT_LT(headViewDirection(Head::C).z(), 0.f);
    EXPECT_LT(headViewDirection(Head::D).z(), 0.f);
    EXPECT_NEAR(headViewDirection(Head::A).x(), -headViewDirection(Head::B).x(), 1e-6f);
    EXPECT_NEAR(headViewDirection(Head::C).x(), -headViewDirection(Head::D).x(), 1e-6f);
    EXPECT_EQ(headViewDirection(Head::Unknown), Eigen::Vector3f::Zero());
}
