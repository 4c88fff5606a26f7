// Determinism: the same recorded input sequence with the same seed gives
// bit-identical decisions and maps; a closed-loop benchmark run twice gives identical
// episodes; and a different seed changes the random selector's draws (so the test can fail).
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "intentnav/config/yaml_config.h"
#include "intentnav/runtime/navigator.h"
#include "intentnav/sim/benchmark/benchmark.h"
#include "intentnav/sim/closed_loop/closed_loop.h"
#include "intentnav/sim/closed_loop/house_world.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/world/house.h"
#include "intentnav/sim/world/simulated_detector.h"
#include "reliability/reliability_rig.h"

namespace intentnav::reliability {
namespace {

constexpr uint32_t kHouse = 100003;           // val house of the closed-loop tests
constexpr int32_t kActions = 40;              // per recorded / benchmarked episode
constexpr int32_t kSide = 160, kSideH = 120;  // small frames: fast under TSan

// One recorded sensor cycle: what a robot log would hold.
struct Frame {
  double stamp = 0.0;
  Pose3 body = Pose3::Identity();
  Pose3 camera = Pose3::Identity();
  std::vector<float> depth;
  std::vector<uint8_t> rgb;
  std::vector<target::Detection> detections;
};

struct Recording {
  std::string goal;
  map::PinholeIntrinsics k;
  std::vector<Frame> frames;
};

sim::ClosedLoopOptions SmallLoop() {
  sim::ClosedLoopOptions o;
  o.camera.width = kSide;
  o.camera.height = kSideH;
  o.decision_timeout = 30.0;
  o.track_explored_area = false;
  return o;
}

std::vector<sim::Episode> Episodes(int n) {
  std::vector<sim::Episode> eps;
  EXPECT_TRUE(
      sim::GenerateEpisodes(sim::GenerateHouse(kHouse), n, 0, sim::EpisodeOptions{}, &eps).ok());
  for (sim::Episode& e : eps) e.max_actions = kActions;
  return eps;
}

// Records the frames a nearest agent sees in the simulator (rendered at the true states).
const Recording& Recorded() {
  static const Recording rec = [] {
    Recording r;
    const std::vector<sim::Episode> eps = Episodes(1);
    std::unique_ptr<sim::HouseWorld> world;
    EXPECT_TRUE(sim::HouseWorld::Create(kHouse, sim::AgentBody{}, &world).ok());
    std::unique_ptr<runtime::Navigator> nav;
    EXPECT_TRUE(runtime::Navigator::Create(runtime::NavigatorOptions{}, &nav).ok());
    const sim::ClosedLoopOptions o = SmallLoop();
    r.goal = eps[0].object_category;
    r.k = map::IntrinsicsFromHfov(kSide, kSideH, o.camera.hfov);
    std::mt19937 det_rng(7);
    sim::ClosedLoopResult res;
    const Status s = sim::RunClosedLoopEpisode(
        nav.get(), world.get(), eps[0], o, &res, [&](const sim::ClosedLoopStepView& v) {
          Frame f;
          f.stamp = v.stamp;
          const sim::AgentState& a = *v.before;
          f.body = PoseFromXyzRpy(a.position.x(), a.position.y(), 0, 0, 0, a.yaw);
          f.camera = OpticalFrameOf(
              PoseFromXyzRpy(a.position.x(), a.position.y(), o.camera.mount_height, 0, 0, a.yaw));
          f.depth = v.frame->depth;
          f.rgb = v.frame->rgb;
          for (const sim::Detection& d : sim::SimulateDetections(
                   *v.frame, sim::HouseObjectCategories(), v.stamp, o.detector, &det_rng)) {
            target::Detection t;
            t.label = d.label;
            t.confidence = d.confidence;
            t.x0 = d.x0, t.y0 = d.y0, t.x1 = d.x1, t.y1 = d.y1;
            t.mask = d.mask;
            f.detections.push_back(std::move(t));
          }
          r.frames.push_back(std::move(f));
        });
    EXPECT_TRUE(s.ok()) << s.message();
    return r;
  }();
  return rec;
}

// What a replay produced: every decision and the final map.
struct Replay {
  std::vector<runtime::DecisionRecord> decisions;
  std::vector<runtime::UpdateResult> updates;
  MapSnapshot map;
};

Replay Play(const Recording& rec, const std::string& selector, uint32_t seed) {
  Replay out;
  runtime::NavigatorOptions o;
  o.selection.selector = selector;
  o.selection.seed = seed;
  std::unique_ptr<runtime::Navigator> nav;
  EXPECT_TRUE(runtime::Navigator::Create(o, &nav).ok());
  EXPECT_TRUE(nav->SetGoal(rec.goal).ok());
  uint64_t seen = 0;
  for (const Frame& f : rec.frames) {
    EXPECT_TRUE(nav->PushPose(f.stamp, f.body).ok());
    runtime::DepthFrame d;
    d.stamp = f.stamp;
    d.image = {f.depth.data(), kSide, kSideH, 0, map::DepthEncoding::kFloat32Metres};
    d.intrinsics = rec.k;
    d.has_camera_pose = true;
    d.camera_pose = f.camera;
    EXPECT_TRUE(nav->PushDepth(d).ok());
    runtime::RgbFrame c;
    c.stamp = f.stamp;
    c.data = f.rgb.data();
    c.width = kSide;
    c.height = kSideH;
    EXPECT_TRUE(nav->PushRgb(c).ok());
    EXPECT_TRUE(nav->PushDetections(f.stamp, f.detections).ok());
    runtime::UpdateResult r;
    EXPECT_TRUE(nav->Update(f.stamp, &r).ok());
    EXPECT_TRUE(nav->WaitForDecision(30.0).ok());
    EXPECT_TRUE(nav->Update(f.stamp, &r).ok());
    out.updates.push_back(r);
    runtime::DecisionRecord rec_d;
    if (nav->LastDecision(&rec_d).ok() && rec_d.id != seen && rec_d.chosen >= 0) {
      seen = rec_d.id;
      out.decisions.push_back(rec_d);
    }
  }
  out.map = Snapshot(*nav);
  return out;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectIdentical(const Replay& a, const Replay& b) {
  ASSERT_EQ(a.decisions.size(), b.decisions.size());
  for (std::size_t i = 0; i < a.decisions.size(); ++i) {
    SCOPED_TRACE("decision " + std::to_string(i));
    const runtime::DecisionRecord &x = a.decisions[i], &y = b.decisions[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.trigger, y.trigger);
    EXPECT_EQ(x.chosen, y.chosen);
    EXPECT_EQ(x.selector, y.selector);
    EXPECT_EQ(x.prompt.text, y.prompt.text);
    ASSERT_EQ(x.candidates.size(), y.candidates.size());
    for (std::size_t j = 0; j < x.candidates.size(); ++j) {
      const candidates::Candidate &p = x.candidates[j], &q = y.candidates[j];
      EXPECT_TRUE(SameBits(p.world.x(), q.world.x()) && SameBits(p.world.y(), q.world.y()));
      EXPECT_TRUE(SameBits(p.geodesic, q.geodesic));
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(SameBits(p.feature[k], q.feature[k]));
      EXPECT_EQ(p.type, q.type);
    }
    ASSERT_EQ(x.probabilities.size(), y.probabilities.size());
    for (std::size_t j = 0; j < x.probabilities.size(); ++j)
      EXPECT_TRUE(SameBits(x.probabilities[j], y.probabilities[j]));
    ASSERT_EQ(x.bev.total(), y.bev.total());
    EXPECT_EQ(std::memcmp(x.bev.data, y.bev.data, x.bev.total() * x.bev.elemSize()), 0);
  }
  ASSERT_EQ(a.updates.size(), b.updates.size());
  for (std::size_t i = 0; i < a.updates.size(); ++i) {
    const runtime::UpdateResult &x = a.updates[i], &y = b.updates[i];
    EXPECT_EQ(x.state, y.state) << i;
    EXPECT_EQ(x.decision, y.decision) << i;
    EXPECT_EQ(x.has_waypoint, y.has_waypoint) << i;
    EXPECT_TRUE(SameBits(x.waypoint.position.x(), y.waypoint.position.x()) &&
                SameBits(x.waypoint.position.y(), y.waypoint.position.y()))
        << i;
  }
  EXPECT_TRUE(a.map == b.map);
}

TEST(Determinism, SameRecordingAndSeedGiveBitIdenticalDecisionsAndMaps) {
  const Recording& rec = Recorded();
  ASSERT_GE(rec.frames.size(), 20u);
  for (const char* selector : {"nearest", "random"}) {
    SCOPED_TRACE(selector);
    const Replay a = Play(rec, selector, 11), b = Play(rec, selector, 11);
    ASSERT_GE(a.decisions.size(), 2u);
    ExpectIdentical(a, b);
    EXPECT_GT(a.map.Count(map::Layer::kExplored), 0u);
  }
}

TEST(Determinism, DifferentSeedChangesTheRandomSelectorsDraws) {
  const Recording& rec = Recorded();
  // Several seeds: some pair must differ in at least one chosen index (with two or more
  // candidates per decision, equal draws for every seed would mean the seed is ignored).
  std::vector<std::vector<int>> chosen;
  bool multi = false;
  for (uint32_t seed : {1u, 2u, 3u}) {
    const Replay r = Play(rec, "random", seed);
    std::vector<int> c;
    for (const runtime::DecisionRecord& d : r.decisions) {
      c.push_back(d.chosen);
      multi = multi || d.candidates.size() >= 2;
    }
    chosen.push_back(c);
  }
  ASSERT_TRUE(multi) << "the recording never offered two candidates";
  bool differs = false;
  for (std::size_t i = 1; i < chosen.size(); ++i) differs = differs || chosen[i] != chosen[0];
  EXPECT_TRUE(differs);
}

TEST(Determinism, ClosedLoopBenchmarkRunTwiceGivesIdenticalEpisodes) {
  const std::vector<sim::Episode> eps = Episodes(2);
  ASSERT_EQ(eps.size(), 2u);
  for (const char* selector : {"nearest", "random"}) {
    SCOPED_TRACE(selector);
    sim::BenchmarkOptions o;
    o.navigator.selection.selector = selector;
    o.navigator.selection.seed = 5;
    o.closed_loop = SmallLoop();
    o.closed_loop.seed = 5;
    o.jobs = 1;
    sim::BenchmarkResult one, two;
    ASSERT_TRUE(sim::RunBenchmark(eps, o, &one).ok());
    ASSERT_TRUE(sim::RunBenchmark(eps, o, &two).ok());
    ASSERT_EQ(one.episodes.size(), two.episodes.size());
    for (std::size_t i = 0; i < one.episodes.size(); ++i) {
      const sim::BenchmarkEpisode &a = one.episodes[i], &b = two.episodes[i];
      SCOPED_TRACE(a.episode_id);
      EXPECT_EQ(a.error, "");
      EXPECT_EQ(a.actions, b.actions);
      EXPECT_EQ(a.decisions, b.decisions);
      EXPECT_EQ(a.collisions, b.collisions);
      EXPECT_EQ(a.forced_decisions, b.forced_decisions);
      EXPECT_EQ(a.final_state, b.final_state);
      EXPECT_EQ(a.target_accepted, b.target_accepted);
      EXPECT_EQ(a.metrics.success, b.metrics.success);
      EXPECT_TRUE(SameBits(a.metrics.spl, b.metrics.spl));
      EXPECT_TRUE(SameBits(a.metrics.path_length, b.metrics.path_length));
      EXPECT_TRUE(SameBits(a.metrics.dtg, b.metrics.dtg));
      EXPECT_GT(a.decisions, 0);
    }
  }
}

}  // namespace
}  // namespace intentnav::reliability
