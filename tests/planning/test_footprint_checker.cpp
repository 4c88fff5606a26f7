#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "intentnav/map/cell_flags.h"
#include "intentnav/planning/footprint_checker.h"

namespace intentnav::planning {
namespace {

using Eigen::Vector2d;
using map::CellIndex;
using map::CellRect;

constexpr double kRes = 0.05;
constexpr double kPi = 3.14159265358979323846;

// 100 x 100 cells (5 m) at the origin, all explored free. Cell (row, col) covers
// x in [col r, (col+1) r], y in [-(row+1) r, -row r].
struct Map {
  CellRect window{0, 0, 100, 100};
  std::vector<uint8_t> flags = std::vector<uint8_t>(100 * 100, map::kExplored);
  uint8_t& at(int row, int col) {
    return flags[(row - window.row0) * window.cols + col - window.col0];
  }
  void Occupy(int row, int col) { at(row, col) |= map::kOccupied; }
};

FootprintOptions Box(double length, double width, double margin = 0.0) {
  FootprintOptions o;
  o.shape = FootprintShape::kBox;
  o.length = length;
  o.width = width;
  o.margin = margin;
  return o;
}

FootprintOptions Cylinder(double radius, double margin = 0.0) {
  FootprintOptions o;
  o.shape = FootprintShape::kCylinder;
  o.radius = radius;
  o.margin = margin;
  return o;
}

bool Hit(const FootprintChecker& c, Vector2d p, double yaw) {
  bool hit = false;
  const Status s = c.Collides(p, yaw, &hit);
  EXPECT_TRUE(s.ok()) << s.message();
  return hit;
}

// The vertex of a (half_length, half_width) box at `yaw` with the largest world x, relative to
// the centre.
Vector2d EasternmostVertex(double hl, double hw, double yaw) {
  Vector2d best(-1e9, 0.0);
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      const Vector2d v(std::cos(yaw) * sx * hl - std::sin(yaw) * sy * hw,
                       std::sin(yaw) * sx * hl + std::cos(yaw) * sy * hw);
      if (v.x() > best.x()) best = v;
    }
  }
  return best;
}

TEST(FootprintChecker, BoxReachFlipsWithYawAtTheAnalyticDistance) {
  // One occupied cell (50, 50): west edge x = 2.50, y in [-2.55, -2.50].
  Map m;
  m.Occupy(50, 50);
  FootprintChecker c(Box(0.5, 0.4));  // half extents 0.25 x 0.20
  ASSERT_TRUE(c.SetMap(m.flags.data(), m.window, kRes).ok());
  const double edge = 2.50, cell_mid_y = -2.525;
  // The box's eastward reach is hl |cos| + hw |sin|; its easternmost vertex is put at the cell's
  // mid-height, so the box enters the cell exactly when the reach passes the edge.
  for (double yaw : {0.0, 0.3, kPi / 4, kPi / 2, 2.0, -kPi / 4, 5 * kPi / 4, 3.0}) {
    const double reach = 0.25 * std::abs(std::cos(yaw)) + 0.20 * std::abs(std::sin(yaw));
    const Vector2d v = EasternmostVertex(0.25, 0.20, yaw);
    ASSERT_NEAR(v.x(), reach, 1e-12);
    const double y = cell_mid_y - v.y();
    EXPECT_TRUE(Hit(c, {edge - reach + 0.001, y}, yaw)) << "yaw " << yaw;
    EXPECT_FALSE(Hit(c, {edge - reach - 0.001, y}, yaw)) << "yaw " << yaw;
  }
  // The brief's case: centre 0.30 m from the edge. Axis-aligned the box reaches 0.25 m (free);
  // at 45 degrees its corner reaches 0.45 / sqrt(2) = 0.318 m (collides).
  const Vector2d v45 = EasternmostVertex(0.25, 0.20, kPi / 4);
  const Vector2d centre(edge - 0.30, cell_mid_y - v45.y());
  EXPECT_FALSE(Hit(c, centre, 0.0));
  EXPECT_TRUE(Hit(c, centre, kPi / 4));
  EXPECT_FALSE(Hit(c, centre, kPi / 2));  // reach 0.20 m
  // The margin grows every side: 0.25 + 0.06 > 0.30.
  FootprintChecker wide(Box(0.5, 0.4, 0.06));
  ASSERT_TRUE(wide.SetMap(m.flags.data(), m.window, kRes).ok());
  EXPECT_TRUE(Hit(wide, centre, 0.0));
}

TEST(FootprintChecker, CylinderAgainstCellCornerAtRadiusPlusMinusOneMillimetre) {
  Map m;
  m.Occupy(50, 50);  // north-west corner at (2.50, -2.50)
  const Vector2d corner(2.50, -2.50);
  const Vector2d away = Vector2d(-1.0, 1.0).normalized();  // the corner is the nearest point
  FootprintChecker c(Cylinder(0.18));
  ASSERT_TRUE(c.SetMap(m.flags.data(), m.window, kRes).ok());
  for (double yaw : {0.0, 1.0, -2.5}) {  // a cylinder ignores yaw
    EXPECT_TRUE(Hit(c, corner + away * 0.179, yaw));
    EXPECT_FALSE(Hit(c, corner + away * 0.181, yaw));
  }
  // Straight west of the cell's west edge.
  EXPECT_TRUE(Hit(c, {2.50 - 0.179, -2.525}, 0.0));
  EXPECT_FALSE(Hit(c, {2.50 - 0.181, -2.525}, 0.0));
  FootprintChecker padded(Cylinder(0.18, 0.02));
  ASSERT_TRUE(padded.SetMap(m.flags.data(), m.window, kRes).ok());
  EXPECT_TRUE(Hit(padded, corner + away * 0.199, 0.0));
  EXPECT_FALSE(Hit(padded, corner + away * 0.201, 0.0));
}

TEST(FootprintChecker, UnknownCellsCollideOnlyWhenAsked) {
  Map m;
  m.at(50, 50) = 0;  // unexplored, not occupied
  const Vector2d on(2.525, -2.525), off(3.5, -3.5);
  FootprintChecker c(Cylinder(0.18));
  ASSERT_TRUE(c.SetMap(m.flags.data(), m.window, kRes, false).ok());
  EXPECT_FALSE(Hit(c, on, 0.0));
  ASSERT_TRUE(c.SetMap(m.flags.data(), m.window, kRes, true).ok());
  EXPECT_TRUE(Hit(c, on, 0.0));
  EXPECT_FALSE(Hit(c, off, 0.0));
  // Occupied wins regardless of the explored bit.
  m.at(50, 50) = map::kOccupied;
  ASSERT_TRUE(c.SetMap(m.flags.data(), m.window, kRes, false).ok());
  EXPECT_TRUE(Hit(c, on, 0.0));
}

TEST(FootprintChecker, OutsideTheWindowIsFreeAndOffsetWindowsIndexCorrectly) {
  // Window with a negative origin: rows -20..-1 and cols -30..-1 (x in [-1.5, 0], y in [0, 1]).
  Map m;
  m.window = CellRect{-20, -30, 20, 30};
  m.flags.assign(m.window.area(), map::kExplored);
  m.Occupy(-5, -10);  // x in [-0.50, -0.45], y in [0.20, 0.25]
  FootprintChecker c(Cylinder(0.1));
  ASSERT_TRUE(c.SetMap(m.flags.data(), m.window, kRes, true).ok());
  EXPECT_TRUE(Hit(c, {-0.475, 0.225}, 0.0));
  EXPECT_TRUE(Hit(c, {-0.50 - 0.099, 0.225}, 0.0));  // west edge at x = -0.50
  EXPECT_FALSE(Hit(c, {-0.50 - 0.101, 0.225}, 0.0));
  EXPECT_FALSE(Hit(c, {-0.475, 0.225 + 0.3}, 0.0));
  // Straddling the window's east and north edges, and wholly outside: unknown_is_obstacle is
  // on, but outside the window is free.
  EXPECT_FALSE(Hit(c, {0.0, 0.5}, 0.0));
  EXPECT_FALSE(Hit(c, {-0.75, 1.0}, 0.0));
  EXPECT_FALSE(Hit(c, {-10.0, 40.0}, 0.0));
  EXPECT_FALSE(Hit(c, {1e12, -1e12}, 0.0));  // far away, no int32 overflow
  // An occupied cell on the window's border still collides from outside.
  m.Occupy(-20, -1);  // north-east corner cell: x in [-0.05, 0], y in [0.95, 1.0]
  ASSERT_TRUE(c.SetMap(m.flags.data(), m.window, kRes, false).ok());
  EXPECT_TRUE(Hit(c, {0.05, 0.975}, 0.0));
  EXPECT_TRUE(Hit(c, {-0.025, 1.05}, 0.0));
  EXPECT_FALSE(Hit(c, {0.11, 0.975}, 0.0));
}

// A wall along world y at x in [2.50, 2.55] with a doorway of rows 46..53: y in [-2.70, -2.30],
// 0.40 m wide and centred on y = -2.50.
Map Doorway() {
  Map m;
  for (int row = 0; row < 100; ++row) {
    if (row < 46 || row > 53) m.Occupy(row, 50);
  }
  return m;
}

TEST(FootprintChecker, DoorwayNarrowerThanTheBoxAdmitsItOnlyLengthwise) {
  const Map m = Doorway();
  const std::vector<Vector2d> path = {{1.0, -2.5}, {2.0, -2.5}, {4.0, -2.5}};
  // 0.6 m long, 0.3 m wide: driving along the path the 0.3 m side spans the 0.4 m doorway.
  FootprintChecker along(Box(0.6, 0.3));
  ASSERT_TRUE(along.SetMap(m.flags.data(), m.window, kRes).ok());
  int index = 7;
  ASSERT_TRUE(along.FirstCollision(path, &index).ok());
  EXPECT_EQ(index, -1);
  EXPECT_FALSE(Hit(along, {2.525, -2.5}, 0.0));
  EXPECT_TRUE(Hit(along, {2.525, -2.5}, kPi / 2));  // turned across: 0.6 m > 0.4 m
  // At 45 degrees the cross-section through the centre is 2 * 0.15 * sqrt(2) = 0.42 m.
  EXPECT_TRUE(Hit(along, {2.525, -2.5}, kPi / 4));
  // The same box with the long side across (0.3 long, 0.6 wide) hits the jambs on the second
  // segment; the front reaches the wall at x = 2.35, past vertex 1 at x = 2.0.
  FootprintChecker across(Box(0.3, 0.6));
  ASSERT_TRUE(across.SetMap(m.flags.data(), m.window, kRes).ok());
  ASSERT_TRUE(across.FirstCollision(path, &index).ok());
  EXPECT_EQ(index, 1);
  // A 0.36 m cylinder fits, a 0.42 m one does not.
  FootprintChecker small(Cylinder(0.18)), large(Cylinder(0.21));
  ASSERT_TRUE(small.SetMap(m.flags.data(), m.window, kRes).ok());
  ASSERT_TRUE(large.SetMap(m.flags.data(), m.window, kRes).ok());
  ASSERT_TRUE(small.FirstCollision(path, &index).ok());
  EXPECT_EQ(index, -1);
  ASSERT_TRUE(large.FirstCollision(path, &index).ok());
  EXPECT_EQ(index, 1);
}

TEST(FootprintChecker, FirstCollisionReportsTheSegmentAndHonoursTheStep) {
  Map m;
  m.Occupy(20, 50);  // x in [2.50, 2.55], y in [-1.05, -1.00]
  FootprintChecker c(Cylinder(0.18));
  ASSERT_TRUE(c.SetMap(m.flags.data(), m.window, kRes).ok());
  const std::vector<Vector2d> loop = {{1.0, -4.0}, {4.0, -4.0}, {4.0, -1.025}, {1.0, -1.025}};
  int index = 7;
  ASSERT_TRUE(c.FirstCollision(loop, &index).ok());
  EXPECT_EQ(index, 2);  // the obstacle sits in the middle of segment 2
  // Samples at x = 4, 2 and the end (1) straddle the obstacle at x = 2.5 +- 0.2.
  ASSERT_TRUE(c.FirstCollision(loop, &index, 2.0).ok());
  EXPECT_EQ(index, -1);
  ASSERT_TRUE(c.FirstCollision(loop, &index, 0.1).ok());
  EXPECT_EQ(index, 2);
  // Starting on the obstacle: index 0. A single point and an empty path.
  ASSERT_TRUE(c.FirstCollision({{2.5, -1.0}, {1.0, -1.0}}, &index).ok());
  EXPECT_EQ(index, 0);
  ASSERT_TRUE(c.FirstCollision({{2.5, -1.0}}, &index).ok());
  EXPECT_EQ(index, 0);
  ASSERT_TRUE(c.FirstCollision({{1.0, -1.0}}, &index).ok());
  EXPECT_EQ(index, -1);
  index = 7;
  ASSERT_TRUE(c.FirstCollision({}, &index).ok());
  EXPECT_EQ(index, -1);
  // Ending on the obstacle from far away: the last interior samples hit first (segment 0);
  // with a step longer than the segment only the end pose (vertex 1) is checked.
  ASSERT_TRUE(c.FirstCollision({{1.0, -1.025}, {2.525, -1.025}}, &index).ok());
  EXPECT_EQ(index, 0);
  ASSERT_TRUE(c.FirstCollision({{1.0, -1.025}, {2.525, -1.025}}, &index, 10.0).ok());
  EXPECT_EQ(index, 1);
}

TEST(FootprintChecker, PathYawFollowsSegmentsAndTheLastPointKeepsThePreviousOne) {
  // A 0.5 x 0.2 box reaches 0.10 m sideways and 0.25 m fore and aft. The obstacle lies 0.15 m
  // east of (1.0, -2.0): hit at yaw 0, missed at yaw pi/2.
  Map m;
  m.Occupy(40, 23);  // x in [1.15, 1.20], y in [-2.05, -2.00]
  FootprintChecker c(Box(0.5, 0.2));
  ASSERT_TRUE(c.SetMap(m.flags.data(), m.window, kRes).ok());
  EXPECT_TRUE(Hit(c, {1.0, -2.0}, 0.0));
  EXPECT_FALSE(Hit(c, {1.0, -2.0}, kPi / 2));
  int index = 7;
  // Driving north and stopping beside the obstacle: the last pose keeps yaw pi/2.
  ASSERT_TRUE(c.FirstCollision({{1.0, -3.0}, {1.0, -2.0}}, &index).ok());
  EXPECT_EQ(index, -1);
  // A repeated last point keeps the yaw too.
  ASSERT_TRUE(c.FirstCollision({{1.0, -3.0}, {1.0, -2.0}, {1.0, -2.0}}, &index).ok());
  EXPECT_EQ(index, -1);
  // Turning west at (1.0, -2.0): the outgoing pose (yaw pi) swings the tail into the obstacle.
  ASSERT_TRUE(c.FirstCollision({{1.0, -3.0}, {1.0, -2.0}, {0.0, -2.0}}, &index).ok());
  EXPECT_EQ(index, 1);
}

// Exact planar ground truth: signed separation of a rotated rectangle and an axis-aligned
// square along the four separating axes (positive: apart, negative: overlapping).
double Separation(Vector2d p, double yaw, double hl, double hw, Vector2d cell, double half) {
  const std::array<Vector2d, 2> u = {Vector2d(std::cos(yaw), std::sin(yaw)),
                                     Vector2d(-std::sin(yaw), std::cos(yaw))};
  const std::array<Vector2d, 4> axes = {Vector2d::UnitX(), Vector2d::UnitY(), u[0], u[1]};
  double sep = -std::numeric_limits<double>::infinity();
  for (const Vector2d& a : axes) {
    const double box_r = hl * std::abs(a.dot(u[0])) + hw * std::abs(a.dot(u[1]));
    const double cell_r = half * (std::abs(a.x()) + std::abs(a.y()));
    sep = std::max(sep, std::abs(a.dot(cell - p)) - box_r - cell_r);
  }
  return sep;
}

TEST(FootprintChecker, RandomPosesAgreeWithExactPlanarGeometry) {
  Map m;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cell(40, 59);
  std::vector<CellIndex> occupied;
  for (int i = 0; i < 12; ++i) {
    occupied.push_back({cell(rng), cell(rng)});
    m.Occupy(occupied.back().row, occupied.back().col);
  }
  FootprintChecker box(Box(0.5, 0.4, 0.01)), cyl(Cylinder(0.18, 0.01));
  ASSERT_TRUE(box.SetMap(m.flags.data(), m.window, kRes).ok());
  ASSERT_TRUE(cyl.SetMap(m.flags.data(), m.window, kRes).ok());
  const map::GridGeometry geo(kRes);
  std::uniform_real_distribution<double> pos(1.5, 3.5), ang(-kPi, kPi);
  int checked = 0, hits = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Vector2d p(pos(rng), -pos(rng));
    const double yaw = ang(rng);
    double box_sep = 1e9, cyl_sep = 1e9;
    for (const CellIndex& o : occupied) {
      const Vector2d centre = geo.CellCentre(o);
      box_sep = std::min(box_sep, Separation(p, yaw, 0.26, 0.21, centre, kRes / 2));
      const Vector2d d = ((p - centre).cwiseAbs().array() - kRes / 2).cwiseMax(0.0);
      cyl_sep = std::min(cyl_sep, d.norm() - 0.19);
    }
    // Skip poses within 1e-6 m of touching, where either answer is right.
    if (std::abs(box_sep) > 1e-6) {
      EXPECT_EQ(Hit(box, p, yaw), box_sep < 0.0) << p.transpose() << " yaw " << yaw;
      ++checked;
      hits += box_sep < 0.0;
    }
    if (std::abs(cyl_sep) > 1e-6) {
      EXPECT_EQ(Hit(cyl, p, yaw), cyl_sep < 0.0) << p.transpose();
    }
  }
  EXPECT_GT(checked, 2900);
  EXPECT_GT(hits, 300);  // both answers are well represented
  EXPECT_LT(hits, 2700);
}

TEST(FootprintChecker, ValidateRejectsBadOptions) {
  EXPECT_TRUE(FootprintChecker::Validate({}).ok());
  EXPECT_TRUE(FootprintChecker::Validate(Box(0.5, 0.4)).ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<FootprintOptions> bad = {Box(0.0, 0.4),        Box(0.5, -0.1),    Box(inf, 0.4),
                                       Box(0.5, nan),        Cylinder(0.0),     Cylinder(nan),
                                       Cylinder(0.2, -0.01), Cylinder(0.2, nan)};
  FootprintOptions tall = Cylinder(0.2);
  tall.height = 0.0;
  bad.push_back(tall);
  tall.height = inf;
  bad.push_back(tall);
  FootprintOptions shape;
  shape.shape = static_cast<FootprintShape>(7);
  bad.push_back(shape);
  for (const FootprintOptions& o : bad) {
    EXPECT_EQ(FootprintChecker::Validate(o).code(), StatusCode::kInvalidArgument);
  }
  // Only the chosen shape's sizes matter.
  FootprintOptions cylinder_with_junk_box = Cylinder(0.2);
  cylinder_with_junk_box.length = -1.0;
  EXPECT_TRUE(FootprintChecker::Validate(cylinder_with_junk_box).ok());
  // Bad options surface at SetMap, which then leaves the checker without a map.
  Map m;
  FootprintChecker c(Box(-0.5, 0.4));
  EXPECT_EQ(c.SetMap(m.flags.data(), m.window, kRes).code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(c.ready());
  bool hit = true;
  EXPECT_EQ(c.Collides({1.0, -1.0}, 0.0, &hit).code(), StatusCode::kNotReady);
  EXPECT_TRUE(hit);
}

TEST(FootprintChecker, ErrorsReturnTheirCodeAndLeaveTheStateUnchanged) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  FootprintChecker c(Cylinder(0.18));
  bool hit = true;
  int index = 7;
  // Before SetMap.
  EXPECT_FALSE(c.ready());
  EXPECT_EQ(c.Collides({1.0, -1.0}, 0.0, &hit).code(), StatusCode::kNotReady);
  EXPECT_EQ(c.FirstCollision({{1.0, -1.0}, {2.0, -1.0}}, &index).code(), StatusCode::kNotReady);
  EXPECT_TRUE(hit);
  EXPECT_EQ(index, 7);

  Map a;
  a.Occupy(20, 20);  // centre (1.025, -1.025)
  ASSERT_TRUE(c.SetMap(a.flags.data(), a.window, kRes).ok());
  Map b;
  b.Occupy(60, 60);  // centre (3.025, -3.025)
  auto still_map_a = [&] {
    EXPECT_TRUE(c.ready());
    EXPECT_TRUE(Hit(c, {1.025, -1.025}, 0.0));
    EXPECT_FALSE(Hit(c, {3.025, -3.025}, 0.0));
  };
  EXPECT_EQ(c.SetMap(nullptr, b.window, kRes).code(), StatusCode::kNullArgument);
  still_map_a();
  EXPECT_EQ(c.SetMap(b.flags.data(), CellRect{0, 0, 0, 100}, kRes).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(c.SetMap(b.flags.data(), CellRect{0, 0, 100, -1}, kRes).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(c.SetMap(b.flags.data(), CellRect{0, 0, 1 << 14, 1 << 14}, kRes).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(c.SetMap(b.flags.data(), CellRect{INT32_MAX - 10, 0, 100, 100}, kRes).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(c.SetMap(b.flags.data(), b.window, 0.0).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(c.SetMap(b.flags.data(), b.window, -kRes).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(c.SetMap(b.flags.data(), b.window, nan).code(), StatusCode::kNonFinite);
  EXPECT_EQ(c.SetMap(b.flags.data(), b.window, inf).code(), StatusCode::kNonFinite);
  still_map_a();

  EXPECT_EQ(c.Collides({1.025, -1.025}, 0.0, nullptr).code(), StatusCode::kNullArgument);
  hit = false;
  EXPECT_EQ(c.Collides({nan, -1.025}, 0.0, &hit).code(), StatusCode::kNonFinite);
  EXPECT_EQ(c.Collides({1.025, inf}, 0.0, &hit).code(), StatusCode::kNonFinite);
  EXPECT_EQ(c.Collides({1.025, -1.025}, nan, &hit).code(), StatusCode::kNonFinite);
  EXPECT_FALSE(hit);  // output untouched on error

  const std::vector<Vector2d> through_a = {{0.5, -1.025}, {1.5, -1.025}};
  EXPECT_EQ(c.FirstCollision(through_a, nullptr).code(), StatusCode::kNullArgument);
  EXPECT_EQ(c.FirstCollision({{0.5, -1.0}, {nan, -1.0}}, &index).code(), StatusCode::kNonFinite);
  EXPECT_EQ(c.FirstCollision(through_a, &index, nan).code(), StatusCode::kNonFinite);
  EXPECT_EQ(c.FirstCollision(through_a, &index, inf).code(), StatusCode::kNonFinite);
  EXPECT_EQ(c.FirstCollision(through_a, &index, -0.1).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(c.FirstCollision(through_a, &index, 1e-12).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(index, 7);
  still_map_a();
  ASSERT_TRUE(c.FirstCollision(through_a, &index).ok());
  EXPECT_EQ(index, 0);

  // Copies share the map and answer alike.
  const FootprintChecker copy = c;
  EXPECT_TRUE(Hit(copy, {1.025, -1.025}, 0.0));
}

}  // namespace
}  // namespace intentnav::planning
