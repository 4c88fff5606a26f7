#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "intentnav/sim/episodes/episode_metrics.h"

namespace intentnav::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTurn = kPi / 6;  // 30 deg
constexpr double kStep = 0.25;     // m, MOVE_FORWARD
const double kInf = std::numeric_limits<double>::infinity();

// Builds a trajectory by executing discrete actions from a start pose.
class Builder {
 public:
  Builder(double x, double y, double yaw) {
    TrajectoryStep s;
    s.x = x;
    s.y = y;
    s.yaw = yaw;
    s.action = Action::kStop;  // Habitat-Web dummy
    t_.steps.push_back(s);
  }
  Builder& Do(Action a, int times = 1) {
    for (int i = 0; i < times; ++i) {
      TrajectoryStep s = t_.steps.back();
      s.action = a;
      s.target_available.reset();
      s.target_chosen = false;
      if (a == Action::kMoveForward) {
        s.x += kStep * std::cos(s.yaw);
        s.y += kStep * std::sin(s.yaw);
      } else if (a == Action::kTurnLeft) {
        s.yaw += kTurn;
      } else if (a == Action::kTurnRight) {
        s.yaw -= kTurn;
      }
      t_.steps.push_back(s);
    }
    return *this;
  }
  Builder& Sweep() { return Do(Action::kTurnLeft, 12); }
  Trajectory Build() const { return t_; }

 private:
  Trajectory t_;
};

void SetArea(Trajectory* t, double area) {
  for (auto& s : t->steps) s.explored_area = area;
}

// A 2 x 2 m empty room: cells rows [-40, 0), cols [0, 40), i.e. x in [0, 2), y in (0, 2].
// Goal view point at the centre of cell (row -11, col 25): (1.275, 0.525).
class EpisodeMetricsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    nav_.window = map::CellRect{-40, 0, 40, 40};
    nav_.resolution = 0.05;
    nav_.cells.assign(nav_.window.area(), 1);
    ASSERT_TRUE(field_.ComputeFromWorld(nav_, view_points_).ok());
  }
  // Start 1.0 m (20 cells) west of the goal, facing east.
  Builder Start() const { return Builder(0.275, 0.525, 0.0); }

  planning::GridMask nav_;
  std::vector<Eigen::Vector2d> view_points_{Eigen::Vector2d(1.275, 0.525)};
  planning::GeodesicField field_;
  EpisodeMetricsOptions options_;
};

TEST_F(EpisodeMetricsTest, StraightOptimalPathHasSplOne) {
  const Trajectory t = Start().Do(Action::kMoveForward, 4).Do(Action::kStop).Build();
  EpisodeMetrics m;
  ASSERT_TRUE(EvaluateEpisode(t, view_points_, field_, options_, &m).ok());
  EXPECT_TRUE(m.called_stop);
  EXPECT_TRUE(m.success);
  EXPECT_NEAR(m.geodesic_start, 1.0, 1e-9);
  EXPECT_NEAR(m.path_length, 1.0, 1e-9);
  EXPECT_NEAR(m.final_view_point_distance, 0.0, 1e-9);
  EXPECT_NEAR(m.spl, 1.0, 1e-9);
  EXPECT_NEAR(m.soft_spl, 1.0, 1e-9);
  EXPECT_EQ(m.dtg, 0.0);
  EXPECT_FALSE(m.ecr.defined());
  EXPECT_FALSE(m.rrr.defined());
  EXPECT_FALSE(m.commit_rate.defined());
}

TEST_F(EpisodeMetricsTest, PathTwiceAsLongHasSplHalf) {
  // North 0.5 m, back, then east 1 m: p = 2 l.
  const Trajectory t = Start()
                           .Do(Action::kTurnLeft, 3)
                           .Do(Action::kMoveForward, 2)
                           .Do(Action::kTurnLeft, 6)
                           .Do(Action::kMoveForward, 2)
                           .Do(Action::kTurnLeft, 3)
                           .Do(Action::kMoveForward, 4)
                           .Do(Action::kStop)
                           .Build();
  EpisodeMetrics m;
  ASSERT_TRUE(EvaluateEpisode(t, view_points_, field_, options_, &m).ok());
  EXPECT_TRUE(m.success);
  EXPECT_NEAR(m.path_length, 2.0, 1e-9);
  EXPECT_NEAR(m.spl, 0.5, 1e-9);
  EXPECT_NEAR(m.soft_spl, 0.5, 1e-9);
}

TEST_F(EpisodeMetricsTest, FailedEpisodeHasSplZero) {
  EpisodeMetrics m;
  // Reaches the view point but never calls STOP: S = 0, SoftSPL = 1.
  const Trajectory no_stop = Start().Do(Action::kMoveForward, 4).Build();
  ASSERT_TRUE(EvaluateEpisode(no_stop, view_points_, field_, options_, &m).ok());
  EXPECT_FALSE(m.called_stop);
  EXPECT_FALSE(m.success);
  EXPECT_EQ(m.spl, 0.0);
  EXPECT_NEAR(m.soft_spl, 1.0, 1e-9);

  // STOP 0.5 m short: SoftSPL = (1 - 0.5 / 1) * 1 / max(1, 0.5) = 0.5.
  const Trajectory short_stop = Start().Do(Action::kMoveForward, 2).Do(Action::kStop).Build();
  ASSERT_TRUE(EvaluateEpisode(short_stop, view_points_, field_, options_, &m).ok());
  EXPECT_TRUE(m.called_stop);
  EXPECT_FALSE(m.success);
  EXPECT_EQ(m.spl, 0.0);
  EXPECT_NEAR(m.dtg, 0.5, 1e-9);
  EXPECT_NEAR(m.soft_spl, 0.5, 1e-9);

  // Away from the goal: progress clipped at 0.
  const Trajectory away =
      Start().Do(Action::kTurnLeft, 6).Do(Action::kMoveForward).Do(Action::kStop).Build();
  ASSERT_TRUE(EvaluateEpisode(away, view_points_, field_, options_, &m).ok());
  EXPECT_NEAR(m.dtg, 1.25, 1e-9);
  EXPECT_EQ(m.soft_spl, 0.0);

  // Only the start state: no STOP was executed.
  ASSERT_TRUE(EvaluateEpisode(Start().Build(), view_points_, field_, options_, &m).ok());
  EXPECT_FALSE(m.called_stop);
  EXPECT_NEAR(m.soft_spl, 0.0, 1e-9);
}

TEST_F(EpisodeMetricsTest, SuccessUsesEuclideanDistanceToNearestViewPoint) {
  // A second view point 0.08 m north of the position after two moves (0.775, 0.525), in cell
  // (row -13, col 15): geodesic start distance octile(2, 10) from the start cell (-11, 5).
  const std::vector<Eigen::Vector2d> vps{Eigen::Vector2d(1.275, 0.525),
                                         Eigen::Vector2d(0.775, 0.605)};
  planning::GeodesicField field;
  ASSERT_TRUE(field.ComputeFromWorld(nav_, vps).ok());
  const Trajectory t = Start().Do(Action::kMoveForward, 2).Do(Action::kStop).Build();
  EpisodeMetrics m;
  ASSERT_TRUE(EvaluateEpisode(t, vps, field, options_, &m).ok());
  EXPECT_NEAR(m.final_view_point_distance, 0.08, 1e-9);
  EXPECT_TRUE(m.success);
  EXPECT_NEAR(m.geodesic_start, 0.05 * (8 + 2 * std::sqrt(2.0)), 1e-9);
  options_.success_distance = 0.05;
  ASSERT_TRUE(EvaluateEpisode(t, vps, field, options_, &m).ok());
  EXPECT_FALSE(m.success);
}

TEST(SplScalars, ConstructedCases) {
  double v = -1;
  ASSERT_TRUE(Spl(true, 2.0, 4.0, &v).ok());
  EXPECT_DOUBLE_EQ(v, 0.5);
  ASSERT_TRUE(Spl(true, 2.0, 1.5, &v).ok());  // p < l (grid discretisation): capped at 1
  EXPECT_DOUBLE_EQ(v, 1.0);
  ASSERT_TRUE(Spl(false, 2.0, 2.0, &v).ok());
  EXPECT_DOUBLE_EQ(v, 0.0);
  ASSERT_TRUE(Spl(true, 0.0, 0.0, &v).ok());
  EXPECT_DOUBLE_EQ(v, 1.0);
  ASSERT_TRUE(SoftSpl(4.0, 1.0, 6.0, &v).ok());  // 0.75 * 4 / 6
  EXPECT_DOUBLE_EQ(v, 0.5);
  ASSERT_TRUE(SoftSpl(4.0, 5.0, 3.0, &v).ok());
  EXPECT_DOUBLE_EQ(v, 0.0);
  ASSERT_TRUE(SoftSpl(4.0, kInf, 3.0, &v).ok());
  EXPECT_DOUBLE_EQ(v, 0.0);
  ASSERT_TRUE(SoftSpl(2.0, 0.0, 8.0, &v).ok());
  EXPECT_DOUBLE_EQ(v, 0.25);
  ASSERT_TRUE(SoftSpl(0.0, 0.0, 1.0, &v).ok());
  EXPECT_DOUBLE_EQ(v, 0.0);  // l / max(l, p) = 0
  ASSERT_TRUE(SoftSpl(0.0, 0.0, 0.0, &v).ok());
  EXPECT_DOUBLE_EQ(v, 1.0);

  EXPECT_EQ(Spl(true, -1.0, 1.0, &v).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Spl(true, 1.0, -1.0, &v).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Spl(true, kInf, 1.0, &v).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Spl(true, std::nan(""), 1.0, &v).code(), StatusCode::kNonFinite);
  EXPECT_EQ(SoftSpl(1.0, -0.5, 1.0, &v).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(SoftSpl(1.0, std::nan(""), 1.0, &v).code(), StatusCode::kNonFinite);
  EXPECT_EQ(Spl(true, 1.0, 1.0, nullptr).code(), StatusCode::kNullArgument);
}

TEST(LocalScanningRatio, InPlaceRotationAfterSweepIsOne) {
  const Trajectory t = Builder(0, 0, 0).Sweep().Do(Action::kTurnLeft, 20).Build();  // 33 states
  Ratio r;
  ASSERT_TRUE(LocalScanningRatio(t, {}, &r).ok());
  EXPECT_EQ(r.denominator, 33 - 6 + 1 - 12);
  EXPECT_EQ(r.numerator, r.denominator);
  EXPECT_DOUBLE_EQ(r.value, 1.0);
  // Turning right crosses the +-pi wrap: still 150 deg per window.
  ASSERT_TRUE(
      LocalScanningRatio(Builder(0, 0, 3.0).Sweep().Do(Action::kTurnRight, 20).Build(), {}, &r)
          .ok());
  EXPECT_DOUBLE_EQ(r.value, 1.0);
}

TEST(LocalScanningRatio, StraightLineIsZero) {
  const Trajectory t = Builder(0, 0, 0).Sweep().Do(Action::kMoveForward, 20).Build();
  Ratio r;
  ASSERT_TRUE(LocalScanningRatio(t, {}, &r).ok());
  EXPECT_EQ(r.denominator, 16);
  EXPECT_EQ(r.numerator, 0);
  EXPECT_EQ(r.value, 0.0);
}

TEST(LocalScanningRatio, WindowIndexingExcludesSweep) {
  // 18 states: one window, states 12..17, i.e. transitions 13..17 only. With a 65 deg
  // threshold two left turns (60 deg) do not scan although the last sweep turn is adjacent
  // (90 deg if it were counted); three turns (90 deg) do.
  EpisodeMetricsOptions o;
  o.lsr_min_heading_change = 65 * kPi / 180;
  Ratio r;
  ASSERT_TRUE(
      LocalScanningRatio(
          Builder(0, 0, 0).Sweep().Do(Action::kTurnLeft, 2).Do(Action::kOther, 3).Build(), o, &r)
          .ok());
  EXPECT_EQ(r.denominator, 1);
  EXPECT_EQ(r.numerator, 0);
  ASSERT_TRUE(
      LocalScanningRatio(
          Builder(0, 0, 0).Sweep().Do(Action::kTurnLeft, 3).Do(Action::kOther, 2).Build(), o, &r)
          .ok());
  EXPECT_EQ(r.numerator, 1);
  // Turning while moving 0.5 m in the window is not scanning.
  ASSERT_TRUE(
      LocalScanningRatio(
          Builder(0, 0, 0).Sweep().Do(Action::kTurnLeft, 3).Do(Action::kMoveForward, 2).Build(), {},
          &r)
          .ok());
  EXPECT_EQ(r.numerator, 0);
  // Shorter than sweep + window: undefined.
  ASSERT_TRUE(
      LocalScanningRatio(Builder(0, 0, 0).Sweep().Do(Action::kTurnLeft, 4).Build(), {}, &r).ok());
  EXPECT_FALSE(r.defined());
  EXPECT_EQ(r.value, 0.0);
}

Trajectory FromXs(const std::vector<double>& xs) {
  Trajectory t;
  for (double x : xs) {
    TrajectoryStep s;
    s.x = x;
    t.steps.push_back(s);
  }
  return t;
}

TEST(ProbingMotionRatio, OutAndBackProbe) {
  // 15 states along x (exact binary values): out to 1.25 m and back to the start.
  const std::vector<double> out_back{0,    .25, .5,  .75, 1.0, 1.25, 1.25, 1.25,
                                     1.25, 1.0, .75, .5,  .25, .125, 0};
  Ratio r;
  ASSERT_TRUE(ProbingMotionRatio(FromXs(out_back), {}, &r).ok());
  EXPECT_EQ(r.denominator, 1);
  EXPECT_EQ(r.numerator, 1);
  // Returns only to 0.625 m: not a probe.
  std::vector<double> xs = out_back;
  xs.back() = 0.625;
  ASSERT_TRUE(ProbingMotionRatio(FromXs(xs), {}, &r).ok());
  EXPECT_EQ(r.numerator, 0);
  // Gets exactly 1.0 m out (not > 1.0): not a probe.
  xs = {0, .25, .5, .75, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, .75, .5, .25, .125, 0};
  ASSERT_TRUE(ProbingMotionRatio(FromXs(xs), {}, &r).ok());
  EXPECT_EQ(r.numerator, 0);
  // Five more states at the start: windows s = 0..5; only s = 0 probes (s = 1 reaches 1.0 m,
  // s = 2..4 less, s = 5 starts at the far end and does not return).
  xs = out_back;
  xs.insert(xs.end(), 5, 0.0);
  ASSERT_TRUE(ProbingMotionRatio(FromXs(xs), {}, &r).ok());
  EXPECT_EQ(r.denominator, 6);
  EXPECT_EQ(r.numerator, 1);
  // A straight line never returns; turning in place never gets out.
  ASSERT_TRUE(
      ProbingMotionRatio(Builder(0, 0, 0).Do(Action::kMoveForward, 19).Build(), {}, &r).ok());
  EXPECT_EQ(r.denominator, 6);
  EXPECT_EQ(r.numerator, 0);
  ASSERT_TRUE(ProbingMotionRatio(Builder(0, 0, 0).Do(Action::kTurnLeft, 19).Build(), {}, &r).ok());
  EXPECT_EQ(r.numerator, 0);
  ASSERT_TRUE(ProbingMotionRatio(FromXs({0, 1, 2}), {}, &r).ok());
  EXPECT_FALSE(r.defined());
}

TEST(RedundantRevisitRatio, BackAndForthWithNoNewArea) {
  // States: x = 0, .25, .5, .75, 1 (0..4), six turns at 1 (5..10), back .75, .5, .25, 0
  // (11..14). Revisits (left the 0.3 m disc and came back): steps 12, 13 and 14.
  Trajectory t = Builder(0, 0, 0)
                     .Do(Action::kMoveForward, 4)
                     .Do(Action::kTurnLeft, 6)
                     .Do(Action::kMoveForward, 4)
                     .Build();
  ASSERT_EQ(t.steps.size(), 15u);
  SetArea(&t, 3.0);
  Ratio r;
  ASSERT_TRUE(RedundantRevisitRatio(t, {}, &r).ok());
  EXPECT_EQ(r.denominator, 14);
  EXPECT_EQ(r.numerator, 3);
  // Step 13 adds explored area: not redundant.
  for (std::size_t i = 13; i < t.steps.size(); ++i) t.steps[i].explored_area = 3.5;
  ASSERT_TRUE(RedundantRevisitRatio(t, {}, &r).ok());
  EXPECT_EQ(r.numerator, 2);

  // Forward only, no new area: never a revisit.
  Trajectory line = Builder(0, 0, 0).Do(Action::kMoveForward, 10).Build();
  SetArea(&line, 1.0);
  ASSERT_TRUE(RedundantRevisitRatio(line, {}, &r).ok());
  EXPECT_EQ(r.numerator, 0);
  EXPECT_EQ(r.denominator, 10);

  // Without explored area it cannot be computed.
  EXPECT_EQ(RedundantRevisitRatio(Builder(0, 0, 0).Do(Action::kMoveForward).Build(), {}, &r).code(),
            StatusCode::kInvalidArgument);
}

TEST(ExplorationCoverage, HalfObservedGridIsHalf) {
  planning::GridMask reach, seen;
  reach.window = seen.window = map::CellRect{5, -3, 10, 10};
  reach.cells.assign(100, 1);
  seen.cells.assign(100, 0);
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 5; ++c) seen.cells[r * 10 + c] = 1;
  }
  Ratio e;
  ASSERT_TRUE(ExplorationCoverage(reach, seen, &e).ok());
  EXPECT_DOUBLE_EQ(e.value, 0.5);
  EXPECT_EQ(e.denominator, 100);
  // Explored but unreachable cells do not count.
  for (int r = 0; r < 10; ++r) reach.cells[r * 10 + 0] = 0;
  ASSERT_TRUE(ExplorationCoverage(reach, seen, &e).ok());
  EXPECT_EQ(e.numerator, 40);
  EXPECT_EQ(e.denominator, 90);

  planning::GridMask other = seen;
  other.window.col0 = 0;
  EXPECT_EQ(ExplorationCoverage(reach, other, &e).code(), StatusCode::kSizeMismatch);
  other = seen;
  other.cells.pop_back();
  EXPECT_EQ(ExplorationCoverage(reach, other, &e).code(), StatusCode::kSizeMismatch);
  reach.cells.assign(100, 0);
  EXPECT_EQ(ExplorationCoverage(reach, seen, &e).code(), StatusCode::kInvalidArgument);
}

TEST(TargetCommitRate, CountsChosenOverAvailable) {
  Trajectory t = Builder(0, 0, 0).Do(Action::kMoveForward, 7).Build();
  t.steps[1].target_available = true;
  t.steps[1].target_chosen = true;
  t.steps[2].target_available = true;
  t.steps[3].target_available = true;
  t.steps[3].target_chosen = true;
  t.steps[4].target_available = false;
  t.steps[5].target_available = true;
  t.steps[5].target_chosen = true;
  Ratio r;
  ASSERT_TRUE(TargetCommitRate(t, &r).ok());
  EXPECT_EQ(r.numerator, 3);
  EXPECT_EQ(r.denominator, 4);
  EXPECT_DOUBLE_EQ(r.value, 0.75);
  ASSERT_TRUE(TargetCommitRate(Builder(0, 0, 0).Do(Action::kTurnLeft, 3).Build(), &r).ok());
  EXPECT_FALSE(r.defined());
  t.steps[4].target_chosen = true;  // chosen while not available
  EXPECT_EQ(TargetCommitRate(t, &r).code(), StatusCode::kInvalidArgument);
}

TEST_F(EpisodeMetricsTest, FullEpisodeAndAggregate) {
  Trajectory t = Start().Sweep().Do(Action::kMoveForward, 4).Do(Action::kStop).Build();
  for (std::size_t i = 0; i < t.steps.size(); ++i) t.steps[i].explored_area = 0.5 * i;
  t.steps[14].target_available = true;
  planning::GridMask seen = nav_;
  for (std::size_t i = 0; i < seen.cells.size() / 4; ++i) seen.cells[i] = 0;
  const planning::GridMask reach = field_.ReachableMask();
  const CoverageMasks cov{&reach, &seen};
  EpisodeMetrics a, b;
  ASSERT_TRUE(EvaluateEpisode(t, view_points_, field_, options_, &a, &cov).ok());
  EXPECT_TRUE(a.success);
  EXPECT_NEAR(a.spl, 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(a.ecr.value, 0.75);
  EXPECT_EQ(a.lsr.denominator, 18 - 6 + 1 - 12);
  EXPECT_EQ(a.lsr.numerator, 0);
  EXPECT_TRUE(a.rrr.defined());
  EXPECT_EQ(a.rrr.numerator, 0);
  EXPECT_EQ(a.commit_rate.denominator, 1);
  EXPECT_EQ(a.commit_rate.numerator, 0);

  const Trajectory fail = Start().Do(Action::kMoveForward, 2).Do(Action::kStop).Build();
  ASSERT_TRUE(EvaluateEpisode(fail, view_points_, field_, options_, &b).ok());
  b.dtg = kInf;  // as if the episode ended off the navigable grid
  AggregateMetrics agg;
  ASSERT_TRUE(Aggregate({a, b}, &agg).ok());
  EXPECT_EQ(agg.episodes, 2);
  EXPECT_DOUBLE_EQ(agg.success_rate, 50.0);
  EXPECT_NEAR(agg.spl, 50.0, 1e-7);
  EXPECT_NEAR(agg.soft_spl, 75.0, 1e-7);
  EXPECT_EQ(agg.dtg_unreachable, 1);
  EXPECT_EQ(agg.dtg, 0.0);
  EXPECT_EQ(agg.ecr_episodes, 1);
  EXPECT_DOUBLE_EQ(agg.ecr, 0.75);
  EXPECT_EQ(agg.lsr_episodes, 1);
  EXPECT_EQ(agg.pmr_episodes, 1);
  EXPECT_EQ(agg.rrr_episodes, 1);
  EXPECT_EQ(agg.commit_rate_episodes, 1);
  EXPECT_EQ(Aggregate({}, &agg).code(), StatusCode::kInvalidArgument);
  b.spl = std::nan("");
  EXPECT_EQ(Aggregate({a, b}, &agg).code(), StatusCode::kNonFinite);
}

TEST_F(EpisodeMetricsTest, BadInputStatuses) {
  EpisodeMetrics m;
  m.spl = 42;
  const Trajectory good = Start().Do(Action::kMoveForward, 4).Do(Action::kStop).Build();
  EXPECT_EQ(EvaluateEpisode(Trajectory{}, view_points_, field_, options_, &m).code(),
            StatusCode::kInvalidArgument);
  Trajectory t = good;
  t.steps[2].x = std::nan("");
  EXPECT_EQ(EvaluateEpisode(t, view_points_, field_, options_, &m).code(), StatusCode::kNonFinite);
  t = good;
  t.steps[1].yaw = kInf;
  EXPECT_EQ(EvaluateEpisode(t, view_points_, field_, options_, &m).code(), StatusCode::kNonFinite);
  t = good;
  SetArea(&t, 1.0);
  t.steps[3].explored_area = -1.0;
  EXPECT_EQ(EvaluateEpisode(t, view_points_, field_, options_, &m).code(),
            StatusCode::kInvalidArgument);
  t.steps[3].explored_area = std::nan("");
  EXPECT_EQ(EvaluateEpisode(t, view_points_, field_, options_, &m).code(), StatusCode::kNonFinite);
  t.steps[3].explored_area.reset();  // on some steps only
  EXPECT_EQ(EvaluateEpisode(t, view_points_, field_, options_, &m).code(),
            StatusCode::kInvalidArgument);
  t = good;
  t.steps[1].action = static_cast<Action>(99);
  EXPECT_EQ(EvaluateEpisode(t, view_points_, field_, options_, &m).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(EvaluateEpisode(good, {}, field_, options_, &m).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EvaluateEpisode(good, {Eigen::Vector2d(std::nan(""), 0)}, field_, options_, &m).code(),
            StatusCode::kNonFinite);
  EXPECT_EQ(EvaluateEpisode(good, view_points_, planning::GeodesicField(), options_, &m).code(),
            StatusCode::kNotReady);
  EXPECT_EQ(EvaluateEpisode(good, view_points_, field_, options_, nullptr).code(),
            StatusCode::kNullArgument);
  // Start outside the field: no finite geodesic start distance.
  EXPECT_EQ(EvaluateEpisode(Builder(-1, 0.5, 0).Do(Action::kStop).Build(), view_points_, field_,
                            options_, &m)
                .code(),
            StatusCode::kInvalidArgument);
  EpisodeMetricsOptions bad = options_;
  bad.success_distance = -0.1;
  EXPECT_EQ(EvaluateEpisode(good, view_points_, field_, bad, &m).code(),
            StatusCode::kInvalidArgument);
  bad = options_;
  bad.rrr_radius = std::nan("");
  EXPECT_EQ(EvaluateEpisode(good, view_points_, field_, bad, &m).code(), StatusCode::kNonFinite);
  bad = options_;
  bad.lsr_window = 1;
  EXPECT_EQ(LocalScanningRatio(good, bad, &m.lsr).code(), StatusCode::kInvalidArgument);
  // Coverage masks of different windows.
  planning::GridMask small = nav_;
  small.window.rows = 10;
  small.cells.resize(small.window.area());
  const planning::GridMask reach = field_.ReachableMask();
  const CoverageMasks cov{&reach, &small};
  EXPECT_EQ(EvaluateEpisode(good, view_points_, field_, options_, &m, &cov).code(),
            StatusCode::kSizeMismatch);
  EXPECT_EQ(m.spl, 42);  // unchanged on every error
  double p = -1;
  EXPECT_EQ(PathLength(Trajectory{}, &p).code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(PathLength(good, &p).ok());
  EXPECT_NEAR(p, 1.0, 1e-9);
}

}  // namespace
}  // namespace intentnav::sim
