// The Navigator's decision loop on an analytic scene: a 6 x 6 m room whose east wall has a
// 1.2 m doorway onto a corridor, and a chair in the north-west corner.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "intentnav/runtime/navigator.h"
#include "intentnav/runtime/waypoint_follower.h"
#include "support/navigator_rig.h"
#include "support/test_scenes.h"

namespace intentnav::runtime {
namespace {

using testing::BodyPose;
using testing::CameraPose;
using testing::DefaultIntrinsics;
using testing::FirstCorridorDecision;
using testing::FixedSelector;
using testing::GarbageSelector;
using testing::kChairMax;
using testing::kChairMin;
using testing::Rig;
using testing::Scene;

TEST(NavigatorLoop, SweepsTwelveStepsThenDecidesOnAFrontier) {
  Rig rig;
  const std::vector<NavState> states = rig.Sweep(0.0, 0.0);
  // 12 turns of 30 deg complete the sweep: states 0..11 sweep, the 13th observation decides.
  for (int k = 0; k < 12; ++k) EXPECT_EQ(states[k], NavState::kSweeping) << k;
  EXPECT_EQ(states[12], NavState::kNavigating);
  DecisionRecord d;
  ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
  EXPECT_EQ(d.trigger, Trigger::kFirst);
  ASSERT_FALSE(d.candidates.empty());
  ASSERT_GE(d.chosen, 0);
  // Frontiers are in the corridor (beyond the doorway, the only way out), the nearest chosen.
  double best = 1e9;
  for (const candidates::Candidate& c : d.candidates) {
    EXPECT_EQ(c.type, policy::CandidateType::kFrontier);
    EXPECT_GT(c.world.x(), 3.0) << c.world.transpose();
    EXPECT_LT(std::abs(c.world.y()), 0.6) << c.world.transpose();
    ASSERT_TRUE(std::isfinite(c.geodesic));
    best = std::min(best, c.geodesic);
  }
  EXPECT_DOUBLE_EQ(d.candidates[static_cast<std::size_t>(d.chosen)].geodesic, best);
  EXPECT_EQ(d.bev.rows, 448);
  EXPECT_NE(d.prompt.text.find("<id_0>"), std::string::npos);
  EXPECT_NE(d.prompt.text.find("chair"), std::string::npos);
  EXPECT_EQ(d.prompt.images.size(), d.candidates.size() + 1);
}

TEST(NavigatorLoop, ResetNavigatorBehavesLikeAFreshOne) {
  // A navigator reused after Reset() sweeps and decides exactly as a new one, even when the
  // previous episode ended facing another way somewhere else.
  Rig fresh, reused;
  reused.Sweep(0.0, 0.0);
  reused.Observe(-1.0, 1.0, 2.0);
  ASSERT_TRUE(reused.nav().SetGoal("bed").ok());  // a new search begun facing 2 rad
  reused.Step();
  ASSERT_TRUE(reused.nav().Reset().ok());
  const std::vector<NavState> a = fresh.Sweep(1.0, -1.0);
  const std::vector<NavState> b = reused.Sweep(1.0, -1.0);
  EXPECT_EQ(a, b);
  DecisionRecord da, db;
  ASSERT_TRUE(fresh.nav().LastDecision(&da).ok());
  ASSERT_TRUE(reused.nav().LastDecision(&db).ok());
  ASSERT_EQ(da.candidates.size(), db.candidates.size());
  for (std::size_t i = 0; i < da.candidates.size(); ++i)
    EXPECT_EQ(da.candidates[i].world, db.candidates[i].world);
  EXPECT_EQ(da.chosen, db.chosen);
}

TEST(NavigatorLoop, WaypointComesFromTheChosenCandidateAndTheCallbackSeesIt) {
  Rig rig;
  std::vector<WaypointEvent> events;
  rig.nav().SetWaypointCallback([&](const WaypointEvent& e) { events.push_back(e); });
  rig.Sweep(0.0, 0.0);
  UpdateResult r;
  ASSERT_TRUE(rig.nav().Update(rig.now(), &r).ok());
  DecisionRecord d;
  ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
  ASSERT_TRUE(r.has_waypoint);
  EXPECT_EQ(r.decision, d.id);
  EXPECT_EQ(r.waypoint.position, d.candidates[static_cast<std::size_t>(d.chosen)].world);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, WaypointEventKind::kNewWaypoint);
  EXPECT_EQ(events[0].waypoint.position, r.waypoint.position);
}

TEST(NavigatorLoop, PluginSelectorIsHonouredAndSeesImagesAndPrompt) {
  Rig rig;
  auto sel = std::make_unique<FixedSelector>(-1);
  FixedSelector* raw = sel.get();
  ASSERT_TRUE(rig.nav().SetSelector(std::move(sel)).ok());
  rig.Sweep(0.0, 0.0);
  DecisionRecord d;
  ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
  EXPECT_EQ(d.chosen, static_cast<int>(d.candidates.size()) - 1);
  EXPECT_EQ(raw->seen.images.size(), d.candidates.size());
  for (const cv::Mat& m : raw->seen.images) {
    ASSERT_FALSE(m.empty());  // every frontier has a birth frame
    EXPECT_EQ(m.cols, 224);
  }
  EXPECT_EQ(raw->seen.prompt, d.prompt.text);
  // The agent has only turned on the spot at the origin: every candidate's distance from its
  // trajectory is its distance from the origin, and the selector is told the same.
  ASSERT_EQ(raw->seen.candidates.size(), d.candidates.size());
  for (std::size_t i = 0; i < d.candidates.size(); ++i) {
    EXPECT_NEAR(d.candidates[i].trajectory_distance, d.candidates[i].world.norm(), 1e-9);
    EXPECT_EQ(raw->seen.candidates[i].trajectory_distance, d.candidates[i].trajectory_distance);
  }
  cv::Mat img;
  ASSERT_TRUE(rig.nav().CandidateImage(0, &img).ok());
  const cv::Vec3b px = img.at<cv::Vec3b>(img.rows / 2, img.cols / 2);
  EXPECT_NEAR(px[0], 90, 6);  // the flat colour survives JPEG
  EXPECT_NEAR(px[2], 150, 6);
  EXPECT_EQ(rig.nav().CandidateImage(99, &img).code(), StatusCode::kIndexOutOfRange);
}

TEST(NavigatorLoop, BadSelectorOutputIsAnErrorAndNoWaypoint) {
  for (bool throws : {false, true}) {
    Rig rig;
    ASSERT_TRUE(rig.nav().SetSelector(std::make_unique<GarbageSelector>(throws)).ok());
    ASSERT_TRUE(rig.nav().SetGoal("chair").ok());
    Status last;
    UpdateResult r;
    for (int k = 0; k <= 12; ++k) {
      rig.Observe(0, 0, k * M_PI / 6.0);
      ASSERT_TRUE(rig.nav().Update(rig.now(), &r).ok());
      ASSERT_TRUE(rig.nav().WaitForDecision(5.0).ok());
      last = rig.nav().Update(rig.now(), &r);
    }
    EXPECT_EQ(last.code(), StatusCode::kSelectorFailed) << last.message();
    EXPECT_FALSE(r.has_waypoint);
    EXPECT_EQ(r.state, NavState::kDeciding);
  }
}

TEST(NavigatorLoop, SchedulerTriggersPeriodicAndReachedButNeverStopsOnAFrontier) {
  Rig rig;
  rig.Sweep(0.0, 0.0);
  DecisionRecord d;
  ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
  const uint64_t first = d.id;
  // Standing still: the next decision comes after 5 s (20 observations of 0.25 s).
  int steps = 0;
  while (steps < 40) {
    rig.Observe(0, 0, 0);
    rig.Step();
    ++steps;
    ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
    if (d.id != first) break;
  }
  EXPECT_EQ(d.trigger, Trigger::kPeriodic);
  EXPECT_EQ(steps, 20);
  // Teleport onto the waypoint: a reached frontier triggers a new decision, not STOP.
  UpdateResult r;
  ASSERT_TRUE(rig.nav().Update(rig.now(), &r).ok());
  const Eigen::Vector2d w = r.waypoint.position;
  rig.Observe(w.x() - 0.2, w.y(), 0);
  r = rig.Step();
  ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
  EXPECT_EQ(d.trigger, Trigger::kReachedWaypoint);
  EXPECT_NE(r.state, NavState::kStop);
}

TEST(NavigatorLoop, VerifiedTargetBecomesTheLastCandidateAndStopsOnArrival) {
  Rig rig;
  rig.Sweep(0.0, 0.0);
  // Look at the chair (north-west) with detections: 2 of 3 frames accept it.
  const double yaw = std::atan2(2.2, -2.3);
  rig.Observe(0, 0, yaw, true);
  EXPECT_FALSE(rig.nav().target().has_value());  // one positive frame is not enough
  rig.Observe(0, 0, yaw, true);
  ASSERT_TRUE(rig.nav().target().has_value());
  const UpdateResult r = rig.Step();
  DecisionRecord d;
  ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
  EXPECT_EQ(d.trigger, Trigger::kNewTarget);
  ASSERT_FALSE(d.candidates.empty());
  EXPECT_EQ(d.candidates.back().type, policy::CandidateType::kTarget);
  EXPECT_EQ(d.chosen, static_cast<int>(d.candidates.size()) - 1);  // nearest commits
  ASSERT_TRUE(r.has_waypoint);
  EXPECT_TRUE(r.waypoint.is_target);
  // The navigable point is within the default 1.0 m shift of the chair and inside the room.
  const Eigen::Vector2d chair = 0.5 * (kChairMin + kChairMax).head<2>();
  EXPECT_LT((r.waypoint.position - chair).norm(), 0.45 + 1.0);
  EXPECT_GT(r.waypoint.position.x(), -3.0 + 0.18);
  EXPECT_LT(r.waypoint.position.y(), 3.0 - 0.18);
  // The target's memory image is its first frame.
  cv::Mat img;
  EXPECT_TRUE(rig.nav().CandidateImage(static_cast<int>(d.candidates.size()) - 1, &img).ok());
  // Arrive: STOP.
  const Eigen::Vector2d w = r.waypoint.position;
  rig.Observe(w.x(), w.y(), yaw, true);
  EXPECT_EQ(rig.Step().state, NavState::kStop);
}

TEST(NavigatorLoop, UnreachableTargetIsHeldBackWhileTheRobotExplores) {
  // The follower gives up on the target (RequestDecision(true)): the next decisions offer
  // only frontiers for kTargetHoldSeconds (10 s), then the target again.
  Rig rig;
  rig.Sweep(0.0, 0.0);
  const double yaw = std::atan2(2.2, -2.3);
  rig.Observe(0, 0, yaw, true);
  rig.Observe(0, 0, yaw, true);
  ASSERT_TRUE(rig.nav().target().has_value());
  ASSERT_TRUE(rig.Step().waypoint.is_target);
  const double gave_up = rig.now();
  ASSERT_TRUE(rig.nav().RequestDecision(true).ok());
  UpdateResult r = rig.Step();
  DecisionRecord d;
  ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
  EXPECT_EQ(d.trigger, Trigger::kRequested);
  ASSERT_FALSE(d.candidates.empty());
  for (const auto& c : d.candidates) EXPECT_NE(c.type, policy::CandidateType::kTarget);
  EXPECT_FALSE(r.waypoint.is_target);
  EXPECT_TRUE(rig.nav().target().has_value());  // still verified, only held back
  // Forced decisions inside the hold keep offering frontiers only.
  while (rig.now() < gave_up + 9.0) {
    rig.Observe(0, 0, yaw, true);
    ASSERT_TRUE(rig.nav().RequestDecision(false).ok());
    r = rig.Step();
    ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
    for (const auto& c : d.candidates) EXPECT_NE(c.type, policy::CandidateType::kTarget);
  }
  // After the hold the target is a candidate again, and nearest commits to it.
  while (rig.now() < gave_up + 10.5) rig.Observe(0, 0, yaw, true);
  ASSERT_TRUE(rig.nav().RequestDecision(false).ok());
  r = rig.Step();
  ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
  ASSERT_FALSE(d.candidates.empty());
  EXPECT_EQ(d.candidates.back().type, policy::CandidateType::kTarget);
  EXPECT_TRUE(r.waypoint.is_target);
}

TEST(NavigatorLoop, FollowerDrivesThroughTheDoorwayOnPlannedPaths) {
  Rig rig;
  rig.Sweep(0.0, 0.0);
  WaypointFollower follower(&rig.nav());
  // Discrete Habitat actions on the true scene (no collisions checked: paths must be free).
  Eigen::Vector2d p(0, 0);
  double yaw = 0;
  double max_x = 0;
  for (int i = 0; i < 120; ++i) {
    const UpdateResult r = rig.Step();
    planning::DiscreteAction a;
    ASSERT_TRUE(follower.NextAction(r, p, yaw, &a).ok());
    if (a == planning::DiscreteAction::kMoveForward)
      p += 0.25 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    if (a == planning::DiscreteAction::kTurnLeft) yaw += M_PI / 6;
    if (a == planning::DiscreteAction::kTurnRight) yaw -= M_PI / 6;
    // Never inside a wall: the room, the doorway or the corridor.
    const bool in_room = std::abs(p.x()) < 3.0 - 0.1 && std::abs(p.y()) < 3.0 - 0.1;
    const bool in_corridor = p.x() > 2.5 && p.x() < 12.0 && std::abs(p.y()) < 0.6;
    ASSERT_TRUE(in_room || in_corridor) << p.transpose() << " at step " << i;
    max_x = std::max(max_x, p.x());
    rig.Observe(p.x(), p.y(), yaw);
  }
  EXPECT_GT(max_x, 6.0);  // explored down the corridor
  EXPECT_GT(follower.replans(), 1);
}

TEST(NavigatorLoop, FollowerMarksCollisionsWithWhatDepthCannotSeeAndGoesAround) {
  // A glass pillar (invisible to depth) of radius 0.3 m at (1.6, 0) stands on the straight
  // line to the doorway. Forward moves into it do not happen; the follower notices from the
  // unchanged position, marks the obstacle and replans around it.
  Rig rig;
  rig.Sweep(0.0, 0.0);
  WaypointFollower follower(&rig.nav());
  const Eigen::Vector2d pillar(1.6, 0.0);
  Eigen::Vector2d p(0, 0);
  double yaw = 0, max_x = 0;
  int blocked = 0;
  for (int i = 0; i < 120; ++i) {
    const UpdateResult r = rig.Step();
    planning::DiscreteAction a;
    ASSERT_TRUE(follower.NextAction(r, p, yaw, &a).ok());
    if (a == planning::DiscreteAction::kMoveForward) {
      const Eigen::Vector2d q = p + 0.25 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
      if ((q - pillar).norm() < 0.3 + 0.18) {
        ++blocked;  // no sliding: the agent stays
      } else {
        p = q;
      }
    }
    if (a == planning::DiscreteAction::kTurnLeft) yaw += M_PI / 6;
    if (a == planning::DiscreteAction::kTurnRight) yaw -= M_PI / 6;
    if (follower.wants_new_decision()) {
      ASSERT_TRUE(rig.nav().RequestDecision(true).ok());
    }
    max_x = std::max(max_x, p.x());
    rig.Observe(p.x(), p.y(), yaw);
  }
  EXPECT_GT(blocked, 0);
  EXPECT_EQ(follower.collisions(), blocked);
  EXPECT_LT(blocked, 10);  // each bump is remembered, not repeated
  EXPECT_GT(max_x, 6.0);   // and the corridor is still explored
}

TEST(NavigatorLoop, VelocityFollowerMarksAStallAgainstWhatDepthCannotSee) {
  // The same invisible pillar with body velocities at 50 Hz: pressed against it, the robot
  // gets forward commands and does not move (translation blocked, turning allowed); after
  // velocity_blocked_commands of them the follower marks it and goes around.
  Rig rig;
  rig.Sweep(0.0, 0.0);
  WaypointFollowerOptions fo;
  WaypointFollower follower(&rig.nav(), fo);
  const Eigen::Vector2d pillar(1.6, 0.0);
  Eigen::Vector2d p(0, 0);
  double yaw = 0, max_x = 0;
  int stalled_ticks = 0;
  UpdateResult r;
  for (int tick = 0; tick < 50 * 60 && max_x < 6.0; ++tick) {
    if (tick % 10 == 0) {  // sensors at 5 Hz
      rig.Observe(p.x(), p.y(), yaw);
      r = rig.Step();
    }
    planning::VelocityCommand c;
    ASSERT_TRUE(follower.NextVelocity(r, p, yaw, &c).ok());
    const double dt = 0.02;
    const Eigen::Vector2d q = p + dt * Eigen::Vector2d(c.vx * std::cos(yaw) - c.vy * std::sin(yaw),
                                                       c.vx * std::sin(yaw) + c.vy * std::cos(yaw));
    if ((q - pillar).norm() < 0.3 + 0.18) {
      ++stalled_ticks;
    } else {
      p = q;
    }
    yaw += c.wz * dt;
    if (follower.wants_new_decision()) ASSERT_TRUE(rig.nav().RequestDecision(true).ok());
    max_x = std::max(max_x, p.x());
  }
  EXPECT_GT(stalled_ticks, fo.velocity_blocked_commands - 1);  // it did press on the pillar
  EXPECT_GE(follower.collisions(), 1);
  EXPECT_LT(follower.collisions(), 10);  // each stall is remembered, as bumps are
  EXPECT_GT(max_x, 6.0);                 // and the corridor is still explored
}

TEST(NavigatorLoop, PlannedPathStaysOnExploredFreeSpace) {
  Rig rig;
  rig.Sweep(0.0, 0.0);
  std::vector<Eigen::Vector2d> path;
  ASSERT_TRUE(rig.nav().PlanPath({4.0, 0.0}, &path).ok());
  ASSERT_GE(path.size(), 2u);
  EXPECT_NEAR((path.back() - Eigen::Vector2d(4.0, 0.0)).norm(), 0.0, 0.1);
  for (const Eigen::Vector2d& q : path) {
    bool hit = true;
    ASSERT_TRUE(rig.nav().FootprintCollides(q, 0.0, &hit).ok());
    EXPECT_FALSE(hit) << q.transpose();
  }
  // Behind the west wall is never reachable.
  EXPECT_EQ(rig.nav().PlanPath({-5.0, 0.0}, &path).code(), StatusCode::kNotReady);
  EXPECT_EQ(rig.nav().PlanPath({std::nan(""), 0.0}, &path).code(), StatusCode::kNonFinite);
}

TEST(NavigatorLoop, BlacklistedWaypointIsNotOfferedAgain) {
  // The corridor's end is the only frontier: once the follower gives up on it (and recovery
  // is off), nothing is left to explore and the navigator says so instead of offering it again.
  NavigatorOptions o;
  o.selection.recoveries = 0;
  Rig rig(o);
  DecisionRecord d = FirstCorridorDecision(&rig);
  ASSERT_EQ(d.candidates.size(), 1u);
  ASSERT_TRUE(rig.nav().RequestDecision(true).ok());
  UpdateResult r;
  rig.Observe(0, 0, 0);
  r = rig.Step();
  EXPECT_EQ(r.state, NavState::kExhausted);
  EXPECT_FALSE(r.has_waypoint);
  std::vector<frontier::Frontier> f;
  ASSERT_TRUE(rig.nav().ExtractFrontiers(&f).ok());
  EXPECT_TRUE(f.empty());
  // A request without blacklisting re-offers the same frontier.
  Rig again(o);
  again.Sweep(0.0, 0.0);
  ASSERT_TRUE(again.nav().RequestDecision(false).ok());
  again.Observe(0, 0, 0);
  r = again.Step();
  ASSERT_TRUE(again.nav().LastDecision(&d).ok());
  EXPECT_EQ(d.trigger, Trigger::kRequested);
  EXPECT_EQ(r.state, NavState::kNavigating);
}

TEST(NavigatorLoop, GivenUpFrontierIsRetriedOncePerRecoveryBeforeExhausted) {
  // Same corridor, two recoveries: with nothing else left, the given-up frontier is
  // forgotten and offered again, twice; the third give-up is final.
  NavigatorOptions o;
  o.selection.recoveries = 2;
  Rig rig(o);
  const DecisionRecord first = FirstCorridorDecision(&rig);
  ASSERT_EQ(first.candidates.size(), 1u);
  UpdateResult r;
  for (int retry = 1; retry <= 2; ++retry) {
    ASSERT_TRUE(rig.nav().RequestDecision(true).ok());
    rig.Observe(0, 0, 0);
    r = rig.Step();
    EXPECT_EQ(r.state, NavState::kNavigating) << "retry " << retry;
    DecisionRecord d;
    ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
    ASSERT_EQ(d.candidates.size(), 1u);
    EXPECT_LT((d.candidates[0].world - first.candidates[0].world).norm(), 0.5);
  }
  ASSERT_TRUE(rig.nav().RequestDecision(true).ok());
  rig.Observe(0, 0, 0);
  r = rig.Step();
  EXPECT_EQ(r.state, NavState::kExhausted);
  // A new goal starts with its recoveries again.
  ASSERT_TRUE(rig.nav().SetGoal("chair").ok());
  rig.Sweep(0.0, 0.0);
  ASSERT_TRUE(rig.nav().RequestDecision(true).ok());
  rig.Observe(0, 0, 0);
  r = rig.Step();
  EXPECT_EQ(r.state, NavState::kNavigating);
}

TEST(NavigatorLoop, BumpMarksThatCloseTheWayAreForgottenWhenNothingIsReachable) {
  // Bump marks across the corridor cut the agent off from its only frontier. Without recovery
  // that is EXHAUSTED; with it the marked cells are cleared (cells depth saw stay occupied)
  // and the frontier is reachable again.
  for (const int recoveries : {0, 1}) {
    NavigatorOptions o;
    o.selection.recoveries = recoveries;
    Rig rig(o);
    rig.Sweep(0.0, 0.0);
    UpdateResult r;
    ASSERT_TRUE(rig.nav().Update(rig.now(), &r).ok());
    ASSERT_EQ(r.state, NavState::kNavigating);
    std::vector<uint8_t> before;
    map::CellRect window;
    ASSERT_TRUE(rig.nav().Window(MapWindow::kGlobal, &window).ok());
    before.resize(window.area());
    ASSERT_TRUE(
        rig.nav()
            .ReadLayer(MapWindow::kGlobal, map::Layer::kOccupancy, before.data(), window.cols)
            .ok());
    // Bumps facing east in the corridor's entrance (x = 3.0-3.1, |y| < 0.6) close it.
    for (double y = -0.5; y <= 0.5 + 1e-9; y += 0.1) {
      ASSERT_TRUE(rig.nav().MarkCollision({2.8, y}, 0.0).ok());
    }
    std::vector<Eigen::Vector2d> path;
    EXPECT_FALSE(rig.nav().PlanPath({4.0, 0.0}, &path).ok()) << "the bumps close the corridor";
    ASSERT_TRUE(rig.nav().RequestDecision(true).ok());
    rig.Observe(0, 0, 0);
    r = rig.Step();
    if (recoveries == 0) {
      EXPECT_EQ(r.state, NavState::kExhausted);
      continue;
    }
    EXPECT_EQ(r.state, NavState::kNavigating);
    ASSERT_TRUE(rig.nav().PlanPath({4.0, 0.0}, &path).ok());
    std::vector<uint8_t> after(window.area());
    ASSERT_TRUE(
        rig.nav()
            .ReadLayer(MapWindow::kGlobal, map::Layer::kOccupancy, after.data(), window.cols)
            .ok());
    EXPECT_EQ(after, before) << "exactly the bump-marked cells were cleared";
  }
}

TEST(NavigatorLoop, TheNextDecisionMarksTheFrontierBeingFollowed) {
  // The first decision has nothing to follow; the periodic one 5 s later (same pose, same
  // map) marks exactly the frontier the first one chose, for the selector and in the record.
  Rig rig;
  rig.Sweep(0.0, 0.0);
  DecisionRecord first;
  ASSERT_TRUE(rig.nav().LastDecision(&first).ok());
  ASSERT_GE(first.chosen, 0);
  EXPECT_EQ(first.followed, -1);
  const Eigen::Vector2d chosen = first.candidates[static_cast<std::size_t>(first.chosen)].world;
  DecisionRecord next;
  for (int i = 0; i < 40; ++i) {
    rig.Observe(0.0, 0.0, 0.0);
    rig.Step();
    ASSERT_TRUE(rig.nav().LastDecision(&next).ok());
    if (next.id != first.id) break;
  }
  ASSERT_NE(next.id, first.id) << "no periodic decision within 10 s";
  EXPECT_EQ(next.trigger, Trigger::kPeriodic);
  ASSERT_GE(next.followed, 0);
  const std::size_t f = static_cast<std::size_t>(next.followed);
  EXPECT_EQ(next.candidates[f].type, policy::CandidateType::kFrontier);
  for (std::size_t i = 0; i < next.candidates.size(); ++i) {
    EXPECT_LE((next.candidates[f].world - chosen).norm(),
              (next.candidates[i].world - chosen).norm() + 1e-9);
  }
  EXPECT_LT((next.candidates[f].world - chosen).norm(), policy::kFollowedRadius);
}

TEST(NavigatorLoop, ClosedRoomIsExhausted) {
  NavigatorOptions o;
  std::unique_ptr<Navigator> nav;
  ASSERT_TRUE(Navigator::Create(o, &nav).ok());
  sim::BoxScene s;
  testing::AddRoom(&s, -1.5, -1.5, 1.5, 1.5);
  ASSERT_TRUE(nav->SetGoal("bed").ok());
  std::vector<float> depth;
  UpdateResult r;
  std::vector<WaypointEvent> events;
  nav->SetWaypointCallback([&](const WaypointEvent& e) { events.push_back(e); });
  for (int k = 0; k <= 12; ++k) {
    const double t = 0.25 * (k + 1);
    const Pose3 body = BodyPose(0, 0, k * M_PI / 6);
    ASSERT_TRUE(nav->PushPose(t, body).ok());
    s.RenderDepth(CameraPose(body), DefaultIntrinsics(), 640, 480, 10.0, &depth);
    DepthFrame f;
    f.stamp = t;
    f.image = {depth.data(), 640, 480, 0, map::DepthEncoding::kFloat32Metres};
    f.intrinsics = DefaultIntrinsics();
    ASSERT_TRUE(nav->PushDepth(f).ok());
    ASSERT_TRUE(nav->Update(t, &r).ok());
    ASSERT_TRUE(nav->WaitForDecision(5.0).ok());
    ASSERT_TRUE(nav->Update(t, &r).ok());
  }
  EXPECT_EQ(r.state, NavState::kExhausted);
  EXPECT_FALSE(r.has_waypoint);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, WaypointEventKind::kExhausted);
  // The diagnosis says why: no frontier at all, nothing hidden, the agent on free floor.
  SearchDiagnostics d;
  ASSERT_TRUE(nav->Diagnose(&d).ok());
  EXPECT_EQ(d.frontiers, 0);
  EXPECT_EQ(d.behind_bump_marks, 0);
  EXPECT_EQ(d.reachable, 0);
  EXPECT_TRUE(d.agent_on_planner_mask);
}

TEST(NavigatorLoop, BadInputIsRejectedWithoutSideEffects) {
  Rig rig;
  UpdateResult r;
  EXPECT_EQ(rig.nav().Update(0.0, nullptr).code(), StatusCode::kNullArgument);
  EXPECT_EQ(rig.nav().Update(std::nan(""), &r).code(), StatusCode::kNonFinite);
  ASSERT_TRUE(rig.nav().Update(0.0, &r).ok());
  EXPECT_EQ(r.state, NavState::kIdle);
  EXPECT_EQ(rig.nav().SetGoal("unicorn").code(), StatusCode::kUnknownCategory);
  EXPECT_EQ(rig.nav().SetGoal("").code(), StatusCode::kUnknownCategory);
  ASSERT_TRUE(rig.nav().Update(0.0, &r).ok());
  EXPECT_EQ(r.state, NavState::kIdle);  // the failed SetGoal changed nothing
  ASSERT_TRUE(rig.nav().SetGoal("chair").ok());
  EXPECT_EQ(rig.nav().Update(0.0, &r).code(), StatusCode::kNotReady);  // no pose yet
  EXPECT_EQ(rig.nav().WaitForDecision(-1).code(), StatusCode::kInvalidArgument);
  DecisionRecord d;
  EXPECT_EQ(rig.nav().LastDecision(&d).code(), StatusCode::kNotReady);
  cv::Mat img;
  EXPECT_EQ(rig.nav().CandidateImage(0, &img).code(), StatusCode::kNotReady);

  rig.Observe(0, 0, 0);
  std::vector<uint8_t> px(640 * 480 * 3, 7);
  RgbFrame f;
  f.stamp = rig.now();
  f.width = 640;
  f.height = 480;
  EXPECT_EQ(rig.nav().PushRgb(f).code(), StatusCode::kNullArgument);
  f.data = px.data();
  f.stride_bytes = 100;
  EXPECT_EQ(rig.nav().PushRgb(f).code(), StatusCode::kSizeMismatch);
  f.stride_bytes = 0;
  f.encoding = static_cast<PixelEncoding>(7);
  EXPECT_EQ(rig.nav().PushRgb(f).code(), StatusCode::kUnsupportedEncoding);
  f.encoding = PixelEncoding::kRgb8;
  f.panorama = true;
  EXPECT_EQ(rig.nav().PushRgb(f).code(), StatusCode::kSizeMismatch);  // not 2:1
  f.panorama = false;
  f.stamp = rig.now() - 1.0;
  EXPECT_EQ(rig.nav().PushRgb(f).code(), StatusCode::kTimeBackwards);

  target::Detection det;
  det.label = "chair";
  det.x0 = 10, det.y0 = 10, det.x1 = 20, det.y1 = 20;
  det.confidence = 1.5;
  EXPECT_EQ(rig.nav().PushDetections(rig.now(), {det}).code(), StatusCode::kInvalidArgument);
  det.confidence = 0.9;
  det.mask.assign(3, 1);
  EXPECT_EQ(rig.nav().PushDetections(rig.now(), {det}).code(), StatusCode::kSizeMismatch);
  det.mask.clear();
  det.x1 = 700;
  EXPECT_EQ(rig.nav().PushDetections(rig.now(), {det}).code(), StatusCode::kSizeMismatch);
  EXPECT_EQ(rig.nav().PushDetections(std::nan(""), {}).code(), StatusCode::kNonFinite);
  EXPECT_FALSE(rig.nav().target().has_value());
}

TEST(NavigatorLoop, LatencyIsRecordedPerModule) {
  Rig rig;
  rig.Sweep(0.0, 0.0);
  const LatencyReport rep = rig.nav().Latency();
  EXPECT_EQ(rep[LatencyModule::kMapUpdate].count, 13u);
  EXPECT_GE(rep[LatencyModule::kFrontiers].count, 1u);
  EXPECT_EQ(rep[LatencyModule::kSelection].count, 1u);
  EXPECT_EQ(rep[LatencyModule::kRender].count, 1u);
  EXPECT_GT(rep[LatencyModule::kCycle].mean_ms, 0.0);
  rig.nav().ResetLatency();
  EXPECT_EQ(rig.nav().Latency()[LatencyModule::kMapUpdate].count, 0u);
}

}  // namespace
}  // namespace intentnav::runtime

namespace intentnav::runtime {
namespace {

TEST(NavigatorLoop, LidarOnlyRobotLocalisesTheTargetByRayCasting) {
  // No depth camera: the chair's box bearing is ray cast in the LiDAR obstacle map. The body
  // frame is 0.5 m above the floor (as on the wheeled base), so floor returns fall below the
  // obstacle band.
  NavigatorOptions o;
  o.lidar.sector = 2.0 * M_PI;
  o.selection.sweep_angle = 0.0;
  std::unique_ptr<Navigator> nav;
  ASSERT_TRUE(Navigator::Create(o, &nav).ok());
  ASSERT_TRUE(nav->SetGoal("chair").ok());
  const sim::BoxScene scene = Scene();
  const Eigen::Vector3d chair = 0.5 * (kChairMin + kChairMax);
  const double yaw = std::atan2(chair.y(), chair.x());
  cv::Mat rgb(480, 640, CV_8UC3, cv::Scalar(10, 20, 30));
  for (int k = 1; k <= 3; ++k) {
    const double t = 0.25 * k;
    const Pose3 body = PoseFromXyzRpy(0, 0, 0.5, 0, 0, yaw);
    ASSERT_TRUE(nav->PushPose(t, body).ok());
    std::vector<float> pts;
    scene.RenderLidar(body, sim::LidarModel{}, &pts);
    LidarFrame lf;
    lf.stamp = t;
    lf.scan.points = pts.data();
    lf.scan.count = pts.size() / 3;
    ASSERT_TRUE(nav->PushLidar(lf).ok());
    RgbFrame rf;
    rf.stamp = t;
    rf.data = rgb.data;
    rf.width = 640;
    rf.height = 480;
    ASSERT_TRUE(nav->PushRgb(rf).ok());
    // The chair straight ahead: a box around the image centre column.
    target::Detection d;
    d.label = "chair";
    d.confidence = 0.8;
    d.x0 = 300, d.x1 = 340, d.y0 = 250, d.y1 = 330;
    ASSERT_TRUE(nav->PushDetections(t, {d}).ok());
    EXPECT_EQ(nav->target().has_value(), k >= 2) << k;
  }
  const std::optional<target::TargetHypothesis> tgt = nav->target();
  ASSERT_TRUE(tgt.has_value());
  // The hit is on the chair's near face along the bearing; the waypoint is reachable nearby.
  EXPECT_GT(tgt->object.x(), kChairMin.x() - 0.1);
  EXPECT_LT(tgt->object.x(), kChairMax.x() + 0.1);
  EXPECT_GT(tgt->object.y(), kChairMin.y() - 0.1);
  EXPECT_LT((tgt->waypoint - tgt->object.head<2>()).norm(), 1.0 + 1e-6);
}

TEST(NavigatorLoop, PanoramaIsReprojectedIntoThePinholeView) {
  // A 2:1 panorama whose forward half is red and rear half blue: the pinhole view looking
  // forward (yaw offset 0) stores a red birth frame; looking back (offset pi) a blue one.
  for (double offset : {0.0, M_PI}) {
    NavigatorOptions o;
    o.panorama.yaw_offset = offset;
    o.selection.sweep_angle = 0.0;
    Rig rig(o);
    cv::Mat pano(512, 1024, CV_8UC3, cv::Scalar(0, 0, 255));
    pano(cv::Rect(256, 0, 512, 512)).setTo(cv::Scalar(255, 0, 0));  // centre = forward
    ASSERT_TRUE(rig.nav().SetGoal("chair").ok());
    rig.Observe(0, 0, 0);
    RgbFrame f;
    f.stamp = rig.now();
    f.data = pano.data;
    f.width = 1024;
    f.height = 512;
    f.panorama = true;
    ASSERT_TRUE(rig.nav().PushRgb(f).ok());
    std::vector<frontier::Frontier> fr;
    ASSERT_TRUE(rig.nav().ExtractFrontiers(&fr).ok());
    // New frontiers would take this frame; check the stored view directly through a
    // plug-in selector's images after a decision.
    auto sel = std::make_unique<FixedSelector>(0);
    FixedSelector* raw = sel.get();
    ASSERT_TRUE(rig.nav().SetSelector(std::move(sel)).ok());
    ASSERT_TRUE(rig.nav().RequestDecision(false).ok());
    rig.Step();
    ASSERT_FALSE(raw->seen.images.empty());
    const cv::Mat& m = raw->seen.images[0];
    ASSERT_FALSE(m.empty());
    const cv::Vec3b px = m.at<cv::Vec3b>(m.rows / 2, m.cols / 2);
    if (offset == 0.0) {
      EXPECT_GT(px[0], 200) << "forward view should be red";
    } else {
      EXPECT_GT(px[2], 200) << "rear view should be blue";
    }
  }
}

}  // namespace
}  // namespace intentnav::runtime
