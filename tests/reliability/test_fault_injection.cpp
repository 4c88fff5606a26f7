// Fault injection against the Navigator: every fault has one asserted outcome, named
// in the test: an error status with the state unchanged, a safe stop (no waypoint), or a
// decision by the fallback baseline. Never a crash, a hang or a silent wrong command.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "intentnav/config/yaml_config.h"
#include "reliability/reliability_rig.h"

namespace intentnav::reliability {
namespace {

using runtime::DecisionRecord;
using runtime::NavigatorOptions;
using runtime::NavState;
using runtime::SelectorStats;
using runtime::UpdateResult;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

NavigatorOptions WithFallback(const char* fallback, double timeout = 2.0) {
  NavigatorOptions o = FastOptions();
  o.selection.fallback = fallback;
  o.selection.timeout = timeout;
  return o;
}

// Installs `selector`, sets the goal and finishes the sweep, so the next Update requests a
// decision from it. Returns the selector (owned by the navigator).
FaultySelector* StartSearch(Rig* rig, std::unique_ptr<FaultySelector> selector) {
  FaultySelector* raw = selector.get();
  const bool installed = rig->nav().SetSelector(std::move(selector)).ok();
  const bool goal = rig->nav().SetGoal("chair").ok();
  EXPECT_TRUE(installed);
  EXPECT_TRUE(goal);
  rig->LookAround();
  return installed && goal ? raw : nullptr;
}

// ---- configuration ---------------------------------------------------------------------

TEST(FaultInjection, WatchdogKeysAreParsedAndBadValuesAreConfigInvalidValue) {
  NavigatorOptions o;
  EXPECT_EQ(o.selection.timeout, 2.0);
  EXPECT_EQ(o.selection.fallback, "none");
  ASSERT_TRUE(
      config::ParseNavigatorOptions("selection:\n  timeout: 0.75\n  fallback: heading\n", &o).ok());
  EXPECT_EQ(o.selection.timeout, 0.75);
  EXPECT_EQ(o.selection.fallback, "heading");
  for (const char* bad : {"selection:\n  timeout: -1\n", "selection:\n  timeout: .nan\n",
                          "selection:\n  fallback: learned\n", "selection:\n  fallback: x\n"}) {
    NavigatorOptions p;
    const Status s = config::ParseNavigatorOptions(bad, &p);
    EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue) << bad << ": " << s.message();
  }
  NavigatorOptions q;
  q.selection.fallback = "nope";
  std::unique_ptr<runtime::Navigator> nav;
  EXPECT_EQ(runtime::Navigator::Create(q, &nav).code(), StatusCode::kConfigInvalidValue);
  EXPECT_EQ(nav, nullptr);
}

// ---- selector faults -------------------------------------------------------------------

TEST(FaultInjection, ThrowingOrGarbageSelectorIsReplacedByTheNearestFallback) {
  for (Fault f : {Fault::kThrow, Fault::kError, Fault::kWrongCount, Fault::kNaN, Fault::kInf,
                  Fault::kNegative, Fault::kNotNormalised}) {
    SCOPED_TRACE(FaultName(f));
    Rig rig(WithFallback("nearest"));
    ASSERT_TRUE(rig.nav().SetSelector(std::make_unique<FaultySelector>(f)).ok());
    ASSERT_TRUE(rig.nav().SetGoal("chair").ok());
    rig.LookAround();
    UpdateResult r;
    const Status s = rig.Step(&r);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_TRUE(r.new_decision);
    EXPECT_TRUE(r.fallback);
    ASSERT_TRUE(r.has_waypoint);
    EXPECT_EQ(r.state, NavState::kNavigating);
    DecisionRecord d;
    ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
    EXPECT_TRUE(d.fallback);
    EXPECT_EQ(d.selector, "nearest");
    EXPECT_NE(d.failure.find("faulty"), std::string::npos) << d.failure;
    // The nearest baseline's decision, one-hot, on the same candidate set.
    ASSERT_EQ(d.chosen, NearestIndex(d));
    ASSERT_EQ(d.probabilities.size(), d.candidates.size());
    EXPECT_EQ(d.probabilities[static_cast<std::size_t>(d.chosen)], 1.0);
    EXPECT_EQ(r.waypoint.position, d.candidates[static_cast<std::size_t>(d.chosen)].world);
    const SelectorStats st = rig.nav().selector_stats();
    EXPECT_EQ(st.requests, 1u);
    EXPECT_EQ(st.fallbacks, 1u);
    EXPECT_EQ(st.answered, 0u);
    const bool error = f == Fault::kThrow || f == Fault::kError;
    EXPECT_EQ(st.errors, error ? 1u : 0u);
    EXPECT_EQ(st.invalid, error ? 0u : 1u);
  }
}

TEST(FaultInjection, GarbageWithoutFallbackIsSelectorFailedAndNoWaypoint) {
  for (Fault f : {Fault::kThrow, Fault::kError, Fault::kWrongCount, Fault::kNaN, Fault::kInf,
                  Fault::kNegative, Fault::kNotNormalised}) {
    SCOPED_TRACE(FaultName(f));
    Rig rig(WithFallback("none"));
    ASSERT_TRUE(rig.nav().SetSelector(std::make_unique<FaultySelector>(f)).ok());
    ASSERT_TRUE(rig.nav().SetGoal("chair").ok());
    rig.LookAround();
    UpdateResult r;
    ASSERT_TRUE(rig.nav().Update(rig.now(), &r).ok());
    ASSERT_TRUE(rig.nav().WaitForDecision(10.0).ok());
    const Status s = rig.nav().Update(rig.now(), &r);
    EXPECT_EQ(s.code(), StatusCode::kSelectorFailed) << s.message();
    EXPECT_FALSE(r.has_waypoint);  // safe: nothing taken from garbage
    EXPECT_FALSE(r.new_decision);
    EXPECT_EQ(r.state, NavState::kDeciding);
    DecisionRecord d;
    ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
    EXPECT_EQ(d.chosen, -1);
    EXPECT_TRUE(d.probabilities.empty());
    EXPECT_FALSE(d.failure.empty());
    EXPECT_EQ(rig.nav().selector_stats().fallbacks, 0u);
  }
}

TEST(FaultInjection, GarbageAfterAGoodDecisionKeepsThePreviousWaypointWithoutFallback) {
  Rig rig(WithFallback("none"));
  ASSERT_TRUE(rig.nav().SetGoal("chair").ok());
  rig.LookAround();
  UpdateResult good;
  ASSERT_TRUE(rig.Step(&good).ok());
  ASSERT_TRUE(good.has_waypoint);
  ASSERT_TRUE(rig.nav().SetSelector(std::make_unique<FaultySelector>(Fault::kNaN)).ok());
  ASSERT_TRUE(rig.nav().RequestDecision(false).ok());
  UpdateResult r;
  EXPECT_EQ(rig.Step(&r).code(), StatusCode::kSelectorFailed);
  EXPECT_TRUE(r.has_waypoint);
  EXPECT_EQ(r.waypoint.position, good.waypoint.position);
  EXPECT_EQ(r.decision, good.decision);
  EXPECT_EQ(r.state, NavState::kNavigating);
}

TEST(FaultInjection, HungSelectorTimesOutOnTheCallersClockAndTheFallbackDecides) {
  Rig rig(WithFallback("nearest", 2.0));
  auto gate = std::make_shared<Gate>();
  FaultySelector* raw = StartSearch(&rig, std::make_unique<FaultySelector>(Fault::kNone, gate));
  ASSERT_NE(raw, nullptr);
  const double t0 = rig.now();
  UpdateResult r;
  ASSERT_TRUE(rig.nav().Update(t0, &r).ok());
  ASSERT_TRUE(Eventually([&] { return raw->calls.load() == 1; }));
  // Wall time passing does not time it out: only the caller's clock does.
  EXPECT_EQ(rig.nav().WaitForDecision(0.05).code(), StatusCode::kTimeout);
  ASSERT_TRUE(rig.nav().Update(t0 + 1.9, &r).ok());
  EXPECT_FALSE(r.has_waypoint);
  EXPECT_EQ(r.state, NavState::kDeciding);
  // Past the timeout: abandoned, and the nearest baseline decides on the same candidates.
  ASSERT_TRUE(rig.nav().Update(t0 + 2.1, &r).ok());
  EXPECT_TRUE(r.new_decision);
  EXPECT_TRUE(r.fallback);
  ASSERT_TRUE(r.has_waypoint);
  DecisionRecord d;
  ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
  EXPECT_TRUE(d.fallback);
  EXPECT_EQ(d.selector, "nearest");
  EXPECT_NE(d.failure.find("did not answer"), std::string::npos) << d.failure;
  EXPECT_EQ(d.chosen, NearestIndex(d));
  SelectorStats st = rig.nav().selector_stats();
  EXPECT_EQ(st.timeouts, 1u);
  EXPECT_EQ(st.fallbacks, 1u);
  EXPECT_EQ(st.hung_workers, 1u);
  EXPECT_TRUE(rig.nav().WaitForDecision(0.0).ok());  // nothing in flight any more
  // The late answer arrives and is discarded: the fallback's waypoint stays.
  gate->Open();
  ASSERT_TRUE(Eventually([&] { return rig.nav().selector_stats().late_answers == 1; }));
  st = rig.nav().selector_stats();
  EXPECT_EQ(st.hung_workers, 0u);
  UpdateResult after;
  ASSERT_TRUE(rig.nav().Update(t0 + 2.2, &after).ok());
  EXPECT_FALSE(after.new_decision);
  EXPECT_EQ(after.decision, r.decision);
  EXPECT_EQ(after.waypoint.position, r.waypoint.position);
  // A fresh worker serves the next decision, now answered by the (no longer hung) plug-in.
  ASSERT_TRUE(rig.nav().RequestDecision(false).ok());
  rig.set_now(t0 + 2.3);
  ASSERT_TRUE(rig.Step(&after).ok());
  EXPECT_TRUE(after.new_decision);
  EXPECT_FALSE(after.fallback);
  ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
  EXPECT_EQ(d.selector, "faulty");
  EXPECT_EQ(d.chosen, static_cast<int>(d.candidates.size()) - 1);
  EXPECT_EQ(rig.nav().selector_stats().answered, 1u);
}

TEST(FaultInjection, HungSelectorWithoutFallbackIsTimeoutAndNoWaypoint) {
  Rig rig(WithFallback("none", 0.5));
  auto gate = std::make_shared<Gate>();
  FaultySelector* raw = StartSearch(&rig, std::make_unique<FaultySelector>(Fault::kNone, gate));
  ASSERT_NE(raw, nullptr);
  const double t0 = rig.now();
  UpdateResult r;
  ASSERT_TRUE(rig.nav().Update(t0, &r).ok());
  ASSERT_TRUE(Eventually([&] { return raw->calls.load() == 1; }));  // running, blocked
  const Status s = rig.nav().Update(t0 + 0.6, &r);
  EXPECT_EQ(s.code(), StatusCode::kTimeout) << s.message();
  EXPECT_FALSE(r.has_waypoint);
  EXPECT_EQ(r.state, NavState::kDeciding);
  DecisionRecord d;
  ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
  EXPECT_EQ(d.chosen, -1);
  EXPECT_EQ(rig.nav().selector_stats().timeouts, 1u);
  gate->Open();  // the abandoned thread finishes; the navigator is unaffected
  ASSERT_TRUE(Eventually([&] { return rig.nav().selector_stats().late_answers == 1; }));
}

TEST(FaultInjection, TimeoutZeroDisablesTheWatchdog) {
  NavigatorOptions o = WithFallback("nearest", 0.0);
  // Updates 100 s apart stand for a long wait; without a larger limit each would be a
  // TIME_JUMP (pose_history.max_time_jump, 60 s by default).
  o.pose_history.max_time_jump = 1000.0;
  Rig rig(o);
  auto gate = std::make_shared<Gate>();
  ASSERT_NE(StartSearch(&rig, std::make_unique<FaultySelector>(Fault::kNone, gate)), nullptr);
  UpdateResult r;
  ASSERT_TRUE(rig.nav().Update(rig.now(), &r).ok());
  ASSERT_TRUE(rig.nav().Update(rig.now() + 100.0, &r).ok());
  EXPECT_FALSE(r.has_waypoint);  // still waiting for the selector
  gate->Open();
  ASSERT_TRUE(rig.nav().WaitForDecision(20.0).ok());
  ASSERT_TRUE(rig.nav().Update(rig.now() + 100.0, &r).ok());
  EXPECT_TRUE(r.has_waypoint);
  EXPECT_FALSE(r.fallback);
  EXPECT_EQ(rig.nav().selector_stats().timeouts, 0u);
}

TEST(FaultInjection, DestroyingANavigatorWithAHungSelectorReturnsAfterTheTimeout) {
  auto gate = std::make_shared<Gate>();
  auto destroyed = std::make_shared<std::atomic<bool>>(false);
  double seconds = 0.0;
  {
    Rig rig(WithFallback("nearest", 0.3));
    FaultySelector* raw =
        StartSearch(&rig, std::make_unique<FaultySelector>(Fault::kNone, gate, destroyed));
    ASSERT_NE(raw, nullptr);
    UpdateResult r;
    ASSERT_TRUE(rig.nav().Update(rig.now(), &r).ok());
    ASSERT_TRUE(Eventually([&] { return raw->calls.load() == 1; }));  // running, blocked
    const auto t0 = std::chrono::steady_clock::now();
    rig.owned().reset();  // the selector is blocked on the gate
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  EXPECT_GE(seconds, 0.25);
  EXPECT_LT(seconds, 10.0);         // bounded by selection.timeout, not by the hung selector
  EXPECT_FALSE(destroyed->load());  // the detached worker still owns the selector
  gate->Open();
  EXPECT_TRUE(Eventually([&] { return destroyed->load(); }));  // it finished and let go
}

// ---- time ------------------------------------------------------------------------------

TEST(FaultInjection, TimeGoingBackwardsIsTimeBackwardsAndChangesNothing) {
  Rig rig(WithFallback("nearest"));
  ASSERT_TRUE(rig.nav().SetGoal("chair").ok());
  rig.LookAround();
  UpdateResult r;
  ASSERT_TRUE(rig.Step(&r).ok());
  ASSERT_TRUE(r.has_waypoint);
  DecisionRecord before;
  ASSERT_TRUE(rig.nav().LastDecision(&before).ok());
  const MapSnapshot map0 = Snapshot(rig.nav());
  const double t = rig.now();
  const Pose3 body = testing::BodyPose(1.0, 0.0, 0.0);
  // Update with an earlier `now`: refused before anything is applied or triggered.
  UpdateResult back;
  back.decision = 12345;
  EXPECT_EQ(rig.nav().Update(t - 1.0, &back).code(), StatusCode::kTimeBackwards);
  EXPECT_EQ(back.decision, 12345u);  // result untouched
  // Sensors with stamps before their previous frame.
  EXPECT_EQ(rig.nav().PushPose(t - 1.0, body).code(), StatusCode::kTimeBackwards);
  EXPECT_EQ(rig.nav().PushPose(t, body).code(), StatusCode::kTimeBackwards);  // not after
  EXPECT_EQ(rig.nav().PushDepth(rig.Depth(t - 1.0, body)).code(), StatusCode::kTimeBackwards);
  EXPECT_EQ(rig.nav().PushRgb(rig.Rgb(t - 1.0)).code(), StatusCode::kTimeBackwards);
  EXPECT_EQ(rig.nav().PushDetections(t - 1.0, {}).code(), StatusCode::kTimeBackwards);
  EXPECT_TRUE(Snapshot(rig.nav()) == map0);
  DecisionRecord after;
  ASSERT_TRUE(rig.nav().LastDecision(&after).ok());
  EXPECT_EQ(after.id, before.id);
  EXPECT_EQ(after.chosen, before.chosen);
  ASSERT_TRUE(rig.nav().Update(t, &r).ok());  // the same `now` again is fine
  EXPECT_FALSE(r.new_decision);
  EXPECT_EQ(r.decision, before.id);
}

// ---- non-finite input ------------------------------------------------------------------

TEST(FaultInjection, NonFinitePosesStampsAndTimesAreNonFiniteAndChangeNothing) {
  Rig rig;
  ASSERT_TRUE(rig.nav().SetGoal("chair").ok());
  rig.LookAround();
  UpdateResult r;
  ASSERT_TRUE(rig.Step(&r).ok());
  const MapSnapshot map0 = Snapshot(rig.nav());
  const double t = rig.now() + 0.25;
  for (double bad : {kNaN, kInf, -kInf}) {
    Pose3 p = testing::BodyPose(0.5, 0.0, 0.0);
    p.translation().x() = bad;
    EXPECT_EQ(rig.nav().PushPose(t, p).code(), StatusCode::kNonFinite);
    Pose3 q = testing::BodyPose(0.5, 0.0, 0.0);
    q.linear()(0, 0) = bad;
    EXPECT_EQ(rig.nav().PushPose(t, q).code(), StatusCode::kNonFinite);
    EXPECT_EQ(rig.nav().PushPose(bad, testing::BodyPose(0.5, 0, 0)).code(), StatusCode::kNonFinite);
    EXPECT_EQ(rig.nav().PushDepth(rig.Depth(bad, testing::BodyPose(0, 0, 0))).code(),
              StatusCode::kNonFinite);
    runtime::DepthFrame f = rig.Depth(rig.now(), testing::BodyPose(0, 0, 0));
    f.camera_pose.translation().y() = bad;
    EXPECT_EQ(rig.nav().PushDepth(f).code(), StatusCode::kNonFinite);
    EXPECT_EQ(rig.nav().PushRgb(rig.Rgb(bad)).code(), StatusCode::kNonFinite);
    EXPECT_EQ(rig.nav().PushDetections(bad, {}).code(), StatusCode::kNonFinite);
    EXPECT_EQ(rig.nav().Update(bad, &r).code(), StatusCode::kNonFinite);
    std::vector<Eigen::Vector2d> path;
    EXPECT_EQ(rig.nav().PlanPath({bad, 0.0}, &path).code(), StatusCode::kNonFinite);
    EXPECT_EQ(rig.nav().MarkCollision({0.0, bad}, 0.0).code(), StatusCode::kNonFinite);
  }
  EXPECT_TRUE(Snapshot(rig.nav()) == map0);
  ASSERT_TRUE(rig.nav().Update(rig.now(), &r).ok());
  EXPECT_TRUE(r.has_waypoint);
}

TEST(FaultInjection, NonFiniteDepthPixelsAreNoReturnsNotObstacles) {
  // A frame of NaN / inf / negative pixels is accepted (they are "no return") and adds
  // nothing to the map; a finite frame afterwards maps as usual.
  Rig rig;
  ASSERT_TRUE(rig.nav().SetGoal("chair").ok());
  rig.LookAround();
  const MapSnapshot map0 = Snapshot(rig.nav());
  const double t = rig.now() + 0.25;
  const Pose3 body = testing::BodyPose(0.0, 0.0, M_PI / 4);
  ASSERT_TRUE(rig.nav().PushPose(t, body).ok());
  std::vector<float> junk(static_cast<std::size_t>(kW) * kH);
  for (std::size_t i = 0; i < junk.size(); ++i) {
    junk[i] = i % 3 == 0 ? std::nanf("") : (i % 3 == 1 ? INFINITY : -1.0f);
  }
  runtime::DepthFrame f;
  f.stamp = t;
  f.image = {junk.data(), kW, kH, 0, map::DepthEncoding::kFloat32Metres};
  f.intrinsics = SmallIntrinsics();
  map::DepthIntegrationStats stats;
  ASSERT_TRUE(rig.nav().PushDepth(f, &stats).ok());
  const MapSnapshot map1 = Snapshot(rig.nav());
  EXPECT_EQ(map1.Count(map::Layer::kOccupancy), map0.Count(map::Layer::kOccupancy));
  // Non-finite intrinsics are refused.
  runtime::DepthFrame g = rig.Depth(t, body);
  g.intrinsics.fx = kNaN;
  EXPECT_EQ(rig.nav().PushDepth(g).code(), StatusCode::kNonFinite);
  UpdateResult r;
  rig.set_now(t);
  ASSERT_TRUE(rig.Step(&r).ok());
  EXPECT_TRUE(r.has_waypoint);
}

// ---- sensor dropouts, bursts, jumps ----------------------------------------------------

TEST(FaultInjection, DepthDropoutKeepsDecidingOnTheLastMapAndRecoversWhenDepthReturns) {
  Rig rig;
  ASSERT_TRUE(rig.nav().SetGoal("chair").ok());
  rig.Observe(0, 0, 0);  // one view: east, through the doorway
  UpdateResult r;
  ASSERT_TRUE(rig.Step(&r).ok());
  ASSERT_TRUE(r.has_waypoint);
  const MapSnapshot map0 = Snapshot(rig.nav());
  DecisionRecord first;
  ASSERT_TRUE(rig.nav().LastDecision(&first).ok());
  // 6 s of poses only (turning in place): no depth, no RGB.
  double t = rig.now();
  target::Detection det;
  det.label = "chair";
  det.confidence = 0.9;
  det.x0 = 10, det.y0 = 10, det.x1 = 40, det.y1 = 40;
  for (int k = 1; k <= 24; ++k) {
    t += 0.25;
    ASSERT_TRUE(rig.nav().PushPose(t, testing::BodyPose(0, 0, 0.1 * k)).ok());
    // Detections without a depth frame in sync cannot be localised: NOT_READY, no target.
    EXPECT_EQ(rig.nav().PushDetections(t, {det}).code(), StatusCode::kNotReady);
    rig.set_now(t);
    ASSERT_TRUE(rig.Step(&r).ok());
    EXPECT_TRUE(r.has_waypoint);
  }
  EXPECT_FALSE(rig.nav().target().has_value());
  EXPECT_TRUE(Snapshot(rig.nav()) == map0);  // nothing invented while blind
  DecisionRecord periodic;
  ASSERT_TRUE(rig.nav().LastDecision(&periodic).ok());
  EXPECT_GT(periodic.id, first.id);  // the 5 s trigger still fired, on the last map
  EXPECT_EQ(periodic.trigger, runtime::Trigger::kPeriodic);
  EXPECT_GE(periodic.chosen, 0);
  // Depth is back: facing north-west now, the map grows.
  rig.set_now(t);
  rig.Observe(0, 0, 2.4);
  EXPECT_GT(Snapshot(rig.nav()).Count(map::Layer::kExplored), map0.Count(map::Layer::kExplored));
}

TEST(FaultInjection, BurstOfDepthFramesAtOneStampMapsLikeOneFrameAndDecidesOnce) {
  Rig one, burst;
  for (Rig* rig : {&one, &burst}) {
    ASSERT_TRUE(rig->nav().SetGoal("chair").ok());
    rig->Observe(0, 0, 0);
  }
  // 30 copies of the next frame at the same stamp (a queue flushed at once).
  const double t = one.now() + 0.25;
  const Pose3 body = testing::BodyPose(0.0, 0.0, 0.6);
  for (Rig* rig : {&one, &burst}) ASSERT_TRUE(rig->nav().PushPose(t, body).ok());
  ASSERT_TRUE(one.nav().PushDepth(one.Depth(t, body)).ok());
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(burst.nav().PushDepth(burst.Depth(t, body)).ok()) << i;
    ASSERT_TRUE(burst.nav().PushRgb(burst.Rgb(t)).ok()) << i;
  }
  // Poses must strictly increase: a duplicate stamp is refused.
  EXPECT_EQ(burst.nav().PushPose(t, body).code(), StatusCode::kTimeBackwards);
  EXPECT_TRUE(Snapshot(one.nav()) == Snapshot(burst.nav()));
  // Many updates at one `now`: one decision.
  UpdateResult r;
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(burst.nav().Update(t, &r).ok());
  ASSERT_TRUE(burst.nav().WaitForDecision(10.0).ok());
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(burst.nav().Update(t, &r).ok());
  EXPECT_EQ(burst.nav().selector_stats().requests, 1u);
  EXPECT_EQ(r.decision, 1u);
}

TEST(FaultInjection, PoseJumpMovesTheAgentAndTheNextDecisionPlansFromThere) {
  Rig rig;
  ASSERT_TRUE(rig.nav().SetGoal("chair").ok());
  rig.LookAround();
  UpdateResult r;
  ASSERT_TRUE(rig.Step(&r).ok());
  ASSERT_TRUE(r.has_waypoint);
  const MapSnapshot map0 = Snapshot(rig.nav());
  // Out of the grid's range: INVALID_ARGUMENT, nothing moves.
  EXPECT_EQ(rig.nav().PushPose(rig.now() + 0.1, testing::BodyPose(2e6, 0, 0)).code(),
            StatusCode::kInvalidArgument);
  EXPECT_TRUE(Snapshot(rig.nav()) == map0);
  // A relocalisation jump of 5 m into the corridor: accepted; the map follows the agent and
  // the next decision's distances are measured from the new pose.
  rig.Observe(5.0, 0.0, 0.0);
  ASSERT_TRUE(rig.nav().RequestDecision(false).ok());
  ASSERT_TRUE(rig.Step(&r).ok());
  DecisionRecord d;
  ASSERT_TRUE(rig.nav().LastDecision(&d).ok());
  EXPECT_EQ(d.trigger, runtime::Trigger::kRequested);
  ASSERT_FALSE(d.candidates.empty());
  for (const candidates::Candidate& c : d.candidates) {
    EXPECT_GE(c.geodesic + 0.1, (c.world - Eigen::Vector2d(5.0, 0.0)).norm())
        << c.world.transpose();
  }
  map::CellRect local;
  ASSERT_TRUE(rig.nav().Window(runtime::MapWindow::kLocal, &local).ok());
  const map::CellIndex agent{-static_cast<int32_t>(std::floor(0.0 / 0.05)),
                             static_cast<int32_t>(std::floor(5.0 / 0.05))};
  EXPECT_TRUE(local.Contains(agent));
}

}  // namespace
}  // namespace intentnav::reliability
