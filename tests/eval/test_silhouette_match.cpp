#include "camruler/eval/silhouette_match.h"

#include <gtest/gtest.h>

namespace camruler::eval {
namespace {

using Poly = std::vector<cv::Point2d>;

const Poly kSquare = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
// An L: the square [0,10]^2 without its top-right quarter [5,10]^2.
const Poly kL = {{0, 0}, {10, 0}, {10, 5}, {5, 5}, {5, 10}, {0, 10}};

TEST(PolygonContains, InsideAndOutsideASquare) {
  EXPECT_TRUE(polygon_contains(kSquare, {5, 5}));
  EXPECT_TRUE(polygon_contains(kSquare, {0.1, 9.9}));
  EXPECT_FALSE(polygon_contains(kSquare, {-0.1, 5}));
  EXPECT_FALSE(polygon_contains(kSquare, {5, 10.1}));
}

TEST(PolygonContains, TheNotchOfAConcavePolygonIsOutside) {
  EXPECT_TRUE(polygon_contains(kL, {2, 8}));
  EXPECT_TRUE(polygon_contains(kL, {8, 2}));
  EXPECT_FALSE(polygon_contains(kL, {8, 8}));
}

TEST(PolygonContains, EitherWindingAndDegeneratePolygons) {
  const Poly clockwise(kSquare.rbegin(), kSquare.rend());
  EXPECT_TRUE(polygon_contains(clockwise, {5, 5}));
  EXPECT_FALSE(polygon_contains({{0, 0}, {10, 10}}, {5, 5}));
  EXPECT_FALSE(polygon_contains({}, {0, 0}));
}

TEST(VertexCentroid, IsTheMeanOfTheVertices) {
  EXPECT_EQ(vertex_centroid(kSquare), cv::Point2d(5, 5));
  // Not the area centroid, which for the L is (25/6, 25/6).
  EXPECT_EQ(vertex_centroid(kL), cv::Point2d(5, 5));
  EXPECT_EQ(vertex_centroid({}), cv::Point2d(0, 0));
}

TEST(MatchToSilhouettes, OwnerIsTheContainingSilhouetteOrMinusOne) {
  const Poly right = {{20, 0}, {30, 0}, {30, 10}, {20, 10}};
  EXPECT_EQ(match_to_silhouettes({{5, 5}, {25, 5}, {15, 5}}, {kSquare, right}),
            (std::vector<int>{0, 1, -1}));
}

TEST(MatchToSilhouettes, OverlapGoesToTheNearestCentroid) {
  // A small square in front of the big one: centroid (8, 8) against (5, 5).
  const Poly small = {{6, 6}, {10, 6}, {10, 10}, {6, 10}};
  EXPECT_EQ(match_to_silhouettes({{7, 7}, {6.4, 6.4}}, {kSquare, small}), (std::vector<int>{1, 0}));
}

TEST(MatchToSilhouettes, ATieGoesToTheLowerIndex) {
  const Poly same = kSquare;
  EXPECT_EQ(match_to_silhouettes({{2, 5}}, {same, kSquare}), (std::vector<int>{0}));
}

}  // namespace
}  // namespace camruler::eval
