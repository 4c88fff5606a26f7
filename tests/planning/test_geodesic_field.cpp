#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "intentnav/planning/geodesic_field.h"

namespace intentnav::planning {
namespace {

using map::CellIndex;
using map::CellRect;

constexpr double kR = 0.05;
const double kSqrt2 = std::sqrt(2.0);

GridMask Filled(int32_t rows, int32_t cols, uint8_t value, int32_t row0 = 0, int32_t col0 = 0) {
  GridMask m;
  m.window = CellRect{row0, col0, rows, cols};
  m.resolution = kR;
  m.cells.assign(static_cast<std::size_t>(rows) * cols, value);
  return m;
}

void Set(GridMask* m, int32_t r, int32_t c, uint8_t v) {
  m->cells[static_cast<std::size_t>(r - m->window.row0) * m->window.cols + (c - m->window.col0)] =
      v;
}

double Octile(int32_t dr, int32_t dc) {
  const double a = std::abs(dr), b = std::abs(dc);
  return kR * (std::max(a, b) - std::min(a, b) + kSqrt2 * std::min(a, b));
}

TEST(GeodesicField, EmptyGridIsOctileDistance) {
  const GridMask nav = Filled(30, 40, 1, -10, 5);
  GeodesicField field;
  const CellIndex src{3, 17};
  ASSERT_TRUE(field.Compute(nav, {src}).ok());
  EXPECT_EQ(field.sources_used(), 1);
  for (int32_t r = -10; r < 20; ++r) {
    for (int32_t c = 5; c < 45; ++c)
      ASSERT_NEAR(field.DistanceAtCell({r, c}), Octile(r - src.row, c - src.col), 1e-9)
          << r << "," << c;
  }
}

TEST(GeodesicField, MultiSourceTakesNearest) {
  const GridMask nav = Filled(10, 30, 1);
  GeodesicField field;
  ASSERT_TRUE(field.Compute(nav, {{5, 0}, {5, 29}}).ok());
  EXPECT_NEAR(field.DistanceAtCell({5, 10}), 10 * kR, 1e-9);
  EXPECT_NEAR(field.DistanceAtCell({5, 20}), 9 * kR, 1e-9);
  EXPECT_NEAR(field.DistanceAtCell({0, 27}), Octile(5, 2), 1e-9);
}

// 21 x 21 grid, wall in column 10 on rows 0..14; source (2, 5), query (2, 15). The
// shortest path crosses column 10 at the wall's free end (15, 10).
TEST(GeodesicField, DetourAroundWall) {
  GridMask nav = Filled(21, 21, 1);
  for (int32_t r = 0; r <= 14; ++r) Set(&nav, r, 10, 0);
  GeodesicField field;
  ASSERT_TRUE(field.Compute(nav, {{2, 5}}).ok());
  // Grazing the wall end diagonally is allowed: 2 * octile(13, 5).
  EXPECT_NEAR(field.DistanceAtCell({2, 15}), 2 * (8 + 5 * kSqrt2) * kR, 1e-9);
  EXPECT_NEAR(field.DistanceAtCell({2, 15}), 2 * Octile(13, 5), 1e-9);
  EXPECT_TRUE(std::isinf(field.DistanceAtCell({5, 10})));  // wall cell

  // Strict corners: no diagonal next to a wall cell; go (15, 9) -> (15, 10) -> (15, 11).
  GeodesicField strict(GeodesicFieldOptions{true});
  ASSERT_TRUE(strict.Compute(nav, {{2, 5}}).ok());
  EXPECT_NEAR(strict.DistanceAtCell({2, 15}), (2 * (9 + 4 * kSqrt2) + 2) * kR, 1e-9);
}

TEST(GeodesicField, CornerCuttingBetweenTwoBlockedCellsForbidden) {
  // 3 x 3: blocked (0, 1) and (1, 0); (1, 1) is only diagonal to the source (0, 0).
  GridMask nav = Filled(3, 3, 1);
  Set(&nav, 0, 1, 0);
  Set(&nav, 1, 0, 0);
  Set(&nav, 2, 0, 0);
  Set(&nav, 0, 2, 0);
  GeodesicField field;
  ASSERT_TRUE(field.Compute(nav, {{0, 0}}).ok());
  EXPECT_TRUE(std::isinf(field.DistanceAtCell({1, 1})));
  EXPECT_TRUE(std::isinf(field.DistanceAtCell({2, 2})));

  // One blocked side: the diagonal is allowed by default, refused with strict corners.
  GridMask one = Filled(2, 2, 1);
  Set(&one, 0, 1, 0);
  ASSERT_TRUE(field.Compute(one, {{0, 0}}).ok());
  EXPECT_NEAR(field.DistanceAtCell({1, 1}), kSqrt2 * kR, 1e-9);
  GeodesicField strict(GeodesicFieldOptions{true});
  ASSERT_TRUE(strict.Compute(one, {{0, 0}}).ok());
  EXPECT_NEAR(strict.DistanceAtCell({1, 1}), 2 * kR, 1e-9);
}

TEST(GeodesicField, UnreachableIsInfAndReachableMask) {
  GridMask nav = Filled(10, 10, 1);
  for (int32_t r = 0; r < 10; ++r) Set(&nav, r, 4, 0);
  GeodesicField field;
  ASSERT_TRUE(field.Compute(nav, {{5, 1}}).ok());
  EXPECT_NEAR(field.DistanceAtCell({5, 3}), 2 * kR, 1e-9);
  EXPECT_TRUE(std::isinf(field.DistanceAtCell({5, 6})));
  EXPECT_EQ(field.DistanceAtCell({5, 6}), GeodesicField::kUnreachable);
  const GridMask reach = field.ReachableMask();
  EXPECT_EQ(std::count(reach.cells.begin(), reach.cells.end(), 1), 40);
  EXPECT_EQ(reach.cells[5 * 10 + 3], 1);
  EXPECT_EQ(reach.cells[5 * 10 + 6], 0);
}

TEST(GeodesicField, BlockedSourceIsSkipped) {
  GridMask nav = Filled(5, 5, 1);
  Set(&nav, 0, 0, 0);
  GeodesicField field;
  ASSERT_TRUE(field.Compute(nav, {{0, 0}}).ok());
  EXPECT_EQ(field.sources_used(), 0);
  EXPECT_TRUE(std::isinf(field.DistanceAtCell({2, 2})));
  ASSERT_TRUE(field.Compute(nav, {{0, 0}, {4, 4}}).ok());
  EXPECT_EQ(field.sources_used(), 1);
  EXPECT_NEAR(field.DistanceAtCell({4, 2}), 2 * kR, 1e-9);
}

TEST(GeodesicField, WorldQueriesUseGridConvention) {
  // Window rows [-20, 0), cols [0, 20): world x in [0, 1), y in (0, 1].
  const GridMask nav = Filled(20, 20, 1, -20, 0);
  GeodesicField field;
  // World (0.12, 0.33): col floor(2.4) = 2, row floor(-6.6) = -7.
  ASSERT_TRUE(field.ComputeFromWorld(nav, {Eigen::Vector2d(0.12, 0.33)}).ok());
  EXPECT_EQ(field.DistanceAtCell({-7, 2}), 0.0);
  EXPECT_EQ(field.DistanceAt(0.149, 0.301), 0.0);  // same cell
  // (0.37, 0.33): col 7, row -7: five cells east.
  EXPECT_NEAR(field.DistanceAt(0.37, 0.33), 5 * kR, 1e-9);
  // (0.12, 0.58): row floor(-11.6) = -12: five cells north.
  EXPECT_NEAR(field.DistanceAt(0.12, 0.58), 5 * kR, 1e-9);
  EXPECT_TRUE(std::isinf(field.DistanceAt(-0.01, 0.5)));  // west of the window
  EXPECT_TRUE(std::isinf(field.DistanceAt(0.5, -0.01)));  // south of the window
  EXPECT_TRUE(std::isinf(field.DistanceAt(std::nan(""), 0.5)));
  EXPECT_TRUE(std::isinf(field.DistanceAt(1e300, 0.5)));
}

TEST(GeodesicField, BadInput) {
  GeodesicField field;
  GridMask nav = Filled(4, 4, 1);
  EXPECT_EQ(field.Compute(nav, {}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(field.Compute(nav, {{4, 0}}).code(), StatusCode::kIndexOutOfRange);
  EXPECT_TRUE(field.empty());  // unchanged on error
  GridMask wrong = nav;
  wrong.cells.pop_back();
  EXPECT_EQ(field.Compute(wrong, {{0, 0}}).code(), StatusCode::kSizeMismatch);
  GridMask bad_res = nav;
  bad_res.resolution = 0;
  EXPECT_EQ(field.Compute(bad_res, {{0, 0}}).code(), StatusCode::kInvalidArgument);
  bad_res.resolution = std::nan("");
  EXPECT_EQ(field.Compute(bad_res, {{0, 0}}).code(), StatusCode::kNonFinite);
  GridMask empty_window = Filled(0, 4, 1);
  EXPECT_EQ(field.Compute(empty_window, {{0, 0}}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(field.ComputeFromWorld(nav, {Eigen::Vector2d(std::nan(""), 0)}).code(),
            StatusCode::kNonFinite);
  EXPECT_TRUE(field.empty());
}

TEST(NavigableFromOccupancy, ErodesByAgentRadius) {
  GridMask occ = Filled(21, 21, 0);
  Set(&occ, 10, 10, 1);
  GridMask nav;
  ASSERT_TRUE(NavigableFromOccupancy(occ, 0.18, &nav).ok());
  auto at = [&](int32_t r, int32_t c) { return nav.cells[static_cast<std::size_t>(r) * 21 + c]; };
  // Navigable iff (d - 0.5) * 0.05 >= 0.18, i.e. d >= 4.1 cells.
  EXPECT_EQ(at(10, 10), 0);
  EXPECT_EQ(at(10, 14), 0);  // d = 4
  EXPECT_EQ(at(10, 15), 1);  // d = 5
  EXPECT_EQ(at(6, 10), 0);
  EXPECT_EQ(at(5, 10), 1);
  EXPECT_EQ(at(13, 13), 1);  // d = 4.24
  EXPECT_EQ(at(12, 13), 0);  // d = 3.61
  EXPECT_EQ(at(0, 0), 1);
  int blocked = 0;
  for (int32_t r = 0; r < 21; ++r) {
    for (int32_t c = 0; c < 21; ++c) {
      const double d = std::hypot(r - 10, c - 10);
      EXPECT_EQ(at(r, c), (d - 0.5) * kR >= 0.18 - 1e-9 ? 1 : 0) << r << "," << c;
      blocked += at(r, c) == 0;
    }
  }
  EXPECT_GT(blocked, 1);

  ASSERT_TRUE(NavigableFromOccupancy(occ, 0.0, &nav).ok());
  EXPECT_EQ(std::count(nav.cells.begin(), nav.cells.end(), 0), 1);
  ASSERT_TRUE(NavigableFromOccupancy(Filled(3, 3, 0), 0.18, &nav).ok());
  EXPECT_EQ(std::count(nav.cells.begin(), nav.cells.end(), 1), 9);
}

TEST(NavigableFromOccupancy, CorridorNarrowerThanAgentIsClosed) {
  // 0.3 m (6 cells) wide corridor between two walls: agent diameter 0.36 m does not fit.
  GridMask occ = Filled(8, 20, 0);
  for (int32_t c = 0; c < 20; ++c) {
    Set(&occ, 0, c, 1);
    Set(&occ, 7, c, 1);
  }
  GridMask nav;
  ASSERT_TRUE(NavigableFromOccupancy(occ, 0.18, &nav).ok());
  EXPECT_EQ(std::count(nav.cells.begin(), nav.cells.end(), 1), 0);
  // A 0.125 m radius fits only on the middle two rows (d = 3 from both walls).
  ASSERT_TRUE(NavigableFromOccupancy(occ, 0.125, &nav).ok());
  EXPECT_EQ(std::count(nav.cells.begin(), nav.cells.end(), 1), 40);
}

TEST(NavigableFromOccupancy, BadInput) {
  GridMask occ = Filled(3, 3, 0);
  GridMask nav;
  EXPECT_EQ(NavigableFromOccupancy(occ, -0.1, &nav).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(NavigableFromOccupancy(occ, std::nan(""), &nav).code(), StatusCode::kNonFinite);
  EXPECT_EQ(NavigableFromOccupancy(occ, 0.1, nullptr).code(), StatusCode::kNullArgument);
  occ.cells.resize(4);
  EXPECT_EQ(NavigableFromOccupancy(occ, 0.1, &nav).code(), StatusCode::kSizeMismatch);
}

}  // namespace
}  // namespace intentnav::planning
