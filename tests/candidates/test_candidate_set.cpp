#include <gtest/gtest.h>

#include <cmath>

#include "intentnav/candidates/candidate_set.h"
#include "intentnav/map/cell_flags.h"
#include "intentnav/planning/grid_planner.h"

namespace intentnav::candidates {
namespace {

frontier::Frontier At(double x, double y, uint32_t size = 10) {
  frontier::Frontier f;
  f.position = Eigen::Vector2d(x, y);
  f.cell = map::GridGeometry(0.05).WorldToCell(x, y);
  f.size = size;
  return f;
}

CandidateSetInput Input(const std::vector<frontier::Frontier>* fs) {
  CandidateSetInput in;
  in.frontiers = fs;
  in.crop = map::CenteredWindow(map::GridGeometry(0.05).WorldToCell(0.01, -0.01), 448);
  in.agent = Eigen::Vector2d(0.01, -0.01);  // inside cell (0, 0): the crop centre
  in.agent_yaw = M_PI / 2;                  // north
  return in;
}

TEST(CandidateSet, FrontiersInOrderThenTargetWithGeometry) {
  const std::vector<frontier::Frontier> fs = {At(0.025, 5.575), At(3.025, -0.025), At(-2.0, -2.0)};
  CandidateSetInput in = Input(&fs);
  in.target = Eigen::Vector2d(1.0, 1.0);
  std::vector<Candidate> set;
  ASSERT_TRUE(BuildCandidateSet(in, &set).ok());
  ASSERT_EQ(set.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(set[i].id, i);
  EXPECT_EQ(set[3].type, policy::CandidateType::kTarget);
  // First frontier 5.6 m north = 112 px up from the agent pixel (224, 224): straight ahead.
  EXPECT_DOUBLE_EQ(set[0].pixel.row, 224 - 112);
  EXPECT_DOUBLE_EQ(set[0].pixel.col, 224);
  EXPECT_NEAR(set[0].feature[0], 112.0 / 448.0, 1e-12);
  EXPECT_NEAR(set[0].feature[1], 0.0, 1e-12);
  EXPECT_NEAR(set[0].feature[2], 1.0, 1e-12);
  // Second: due east = 90 deg right of a north heading.
  EXPECT_NEAR(set[1].feature[1], -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(set[0].geodesic));  // no field given
}

TEST(CandidateSet, CapAndCropBorder) {
  std::vector<frontier::Frontier> fs;
  for (int i = 0; i < 40; ++i) fs.push_back(At(0.5 * i - 10, 1.0));
  CandidateSetInput in = Input(&fs);
  in.target = Eigen::Vector2d(0.5, 0.5);
  std::vector<Candidate> set;
  ASSERT_TRUE(BuildCandidateSet(in, &set).ok());
  ASSERT_EQ(set.size(), 32u);  // 31 frontiers + the target
  EXPECT_EQ(set[30].world, fs[30].position);
  EXPECT_EQ(set[31].type, policy::CandidateType::kTarget);
  // A frontier 30 m east lies beyond the 22.4 m crop: drawn on the crop's east border.
  const std::vector<frontier::Frontier> far = {At(30.0, 0.0)};
  CandidateSetInput f = Input(&far);
  ASSERT_TRUE(BuildCandidateSet(f, &set).ok());
  ASSERT_EQ(set.size(), 1u);
  EXPECT_FALSE(set[0].inside_crop);
  EXPECT_NEAR(set[0].pixel.col, 447.0, 1e-9);
  EXPECT_NEAR(set[0].pixel.row, 224.0, 0.6);
  EXPECT_NEAR(set[0].feature[0], 600.0 / 448.0, 0.01);  // the true distance
}

// Distances from the origin on a 10 m x 10 m explored map split by a wall at x = 2.
planning::GeodesicField SplitMapField() {
  const map::CellRect w{-100, -100, 200, 200};
  std::vector<uint8_t> flags(w.area(), map::kExplored);
  const map::GridGeometry g(0.05);
  const int wall_col = g.WorldToCell(2.0, 0.0).col - w.col0;
  for (int r = 0; r < w.rows; ++r) flags[r * w.cols + wall_col] |= map::kOccupied;
  planning::GridPlanner planner;
  planning::GeodesicField field;
  if (!planner.SetMap(flags.data(), w, 0.05).ok()) return field;
  (void)planner.DistanceField(g.WorldToCell(0, 0), &field);
  return field;
}

TEST(CandidateSet, UnreachableFrontiersAreDropped) {
  // A 10 m x 10 m explored map split by a wall at x = 2: the frontier beyond it is dropped.
  const planning::GeodesicField field = SplitMapField();
  ASSERT_FALSE(field.empty());
  const std::vector<frontier::Frontier> fs = {At(4.0, 0.0), At(-3.0, 0.0)};
  CandidateSetInput in = Input(&fs);
  in.agent_field = &field;
  std::vector<Candidate> set;
  ASSERT_TRUE(BuildCandidateSet(in, &set).ok());
  ASSERT_EQ(set.size(), 1u);
  EXPECT_EQ(set[0].world, fs[1].position);
  EXPECT_NEAR(set[0].geodesic, 3.0, 0.06);
}

TEST(CandidateSet, UnreachableTargetStaysOfferedWithUnknownDistance) {
  // Same split map: a verified target beyond the wall is kept (last) with a NaN distance, so
  // selectors that validate their input still accept the set.
  const planning::GeodesicField field = SplitMapField();
  ASSERT_FALSE(field.empty());
  const std::vector<frontier::Frontier> fs = {At(-3.0, 0.0)};
  CandidateSetInput in = Input(&fs);
  in.agent_field = &field;
  in.target = Eigen::Vector2d(4.0, 0.0);
  std::vector<Candidate> set;
  ASSERT_TRUE(BuildCandidateSet(in, &set).ok());
  ASSERT_EQ(set.size(), 2u);
  EXPECT_EQ(set[1].type, policy::CandidateType::kTarget);
  EXPECT_TRUE(std::isnan(set[1].geodesic));
  EXPECT_NEAR(set[0].geodesic, 3.0, 0.06);
}

TEST(CandidateSet, BadInput) {
  std::vector<Candidate> set;
  CandidateSetInput in;
  EXPECT_EQ(BuildCandidateSet(in, &set).code(), StatusCode::kNullArgument);
  const std::vector<frontier::Frontier> fs;
  in = Input(&fs);
  in.max_candidates = 33;
  EXPECT_EQ(BuildCandidateSet(in, &set).code(), StatusCode::kInvalidArgument);
  in = Input(&fs);
  in.target = Eigen::Vector2d(NAN, 0);
  EXPECT_EQ(BuildCandidateSet(in, &set).code(), StatusCode::kNonFinite);
}

TEST(CandidateSet, NearestFrontierWithinIgnoresTargetsAndFarFrontiers) {
  std::vector<Candidate> set(3);
  set[0].world = {2.0, 0.0};
  set[1].world = {0.5, 0.0};
  set[2].world = {0.1, 0.0};
  set[2].type = policy::CandidateType::kTarget;  // nearest, but not a frontier
  EXPECT_EQ(NearestFrontierWithin(set, {0.0, 0.0}, 1.5), 1);
  EXPECT_EQ(NearestFrontierWithin(set, {1.9, 0.0}, 1.5), 0);
  EXPECT_EQ(NearestFrontierWithin(set, {0.0, 0.0}, 0.5), -1);  // strictly within the radius
  EXPECT_EQ(NearestFrontierWithin({}, {0.0, 0.0}, 1.5), -1);
}

TEST(CandidateSet, TrajectoryDistanceIsToTheNearestVisitedPoint) {
  // An L-shaped walk along the x axis then up x = 4; distances are to the nearest stored point.
  std::deque<Eigen::Vector2d> walk;
  for (int i = 0; i <= 40; ++i) walk.emplace_back(0.1 * i, 0.0);
  for (int i = 1; i <= 30; ++i) walk.emplace_back(4.0, 0.1 * i);
  std::vector<Candidate> set(4);
  set[0].world = {2.0, 1.5};                     // beside the first leg
  set[1].world = {6.0, 2.0};                     // beside the second leg
  set[2].world = {-3.0, -4.0};                   // beyond the start: 5 m from (0, 0)
  set[3].world = {4.0, 3.0};                     // on the last point
  set[3].type = policy::CandidateType::kTarget;  // targets get it too
  SetTrajectoryDistances(walk, &set);
  EXPECT_NEAR(set[0].trajectory_distance, 1.5, 1e-12);
  EXPECT_NEAR(set[1].trajectory_distance, 2.0, 1e-12);
  EXPECT_NEAR(set[2].trajectory_distance, 5.0, 1e-12);
  EXPECT_NEAR(set[3].trajectory_distance, 0.0, 1e-12);
  SetTrajectoryDistances({}, &set);  // nothing walked yet: unknown
  for (const Candidate& c : set) EXPECT_TRUE(std::isnan(c.trajectory_distance));
  SetTrajectoryDistances(walk, nullptr);  // tolerated
}

}  // namespace
}  // namespace intentnav::candidates
