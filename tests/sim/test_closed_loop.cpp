// Closed-loop ObjectNav with the real Navigator in the synthetic houses: a nearest-frontier
// agent reaches a nearby goal (checked against the sim's ground truth), the benchmark's
// aggregate is the mean of its episodes, and bad CLI-level inputs are errors, not aborts.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "intentnav/config/yaml_config.h"
#include "intentnav/policy/selector.h"
#include "intentnav/runtime/navigator.h"
#include "intentnav/sim/benchmark/benchmark.h"
#include "intentnav/sim/benchmark/benchmark_report.h"
#include "intentnav/sim/closed_loop/closed_loop.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/episodes/episode_runner.h"
#include "intentnav/sim/world/house.h"

namespace intentnav::sim {
namespace {

const std::string kConfig = std::string(INTENTNAV_CONFIG_DIR) + "/habitat_sim.yaml";

runtime::NavigatorOptions NearestOptions() {
  runtime::NavigatorOptions o;
  EXPECT_TRUE(config::LoadNavigatorOptionsFile(kConfig, &o).ok());
  o.selection.selector = "nearest";
  return o;
}

// Val house 100003, episode 1 (episode seed 0, as `intentnav-sim episodes` makes it): a plant
// about 2 m (geodesic) from the start, behind the agent's initial heading.
constexpr uint32_t kHouse = 100003;
constexpr int kEpisode = 1;

std::vector<Episode> HouseEpisodes(uint32_t seed, int n) {
  std::vector<Episode> eps;
  EXPECT_TRUE(GenerateEpisodes(GenerateHouse(seed), n, 0, EpisodeOptions{}, &eps).ok());
  return eps;
}

TEST(ClosedLoop, NearestAgentReachesANearbyGoal) {
  const std::vector<Episode> eps = HouseEpisodes(kHouse, kEpisode + 1);
  ASSERT_GT(eps.size(), static_cast<std::size_t>(kEpisode));
  const Episode& e = eps[kEpisode];
  ASSERT_GE(e.geodesic_distance, 1.5);
  ASSERT_LE(e.geodesic_distance, 6.0);

  std::unique_ptr<runtime::Navigator> nav;
  ASSERT_TRUE(runtime::Navigator::Create(NearestOptions(), &nav).ok());
  std::unique_ptr<HouseWorld> world;
  ASSERT_TRUE(HouseWorld::Create(kHouse, AgentBody{}, &world).ok());
  ClosedLoopResult r;
  int observed = 0;
  ASSERT_TRUE(RunClosedLoopEpisode(nav.get(), world.get(), e, ClosedLoopOptions{}, &r,
                                   [&](const ClosedLoopStepView& v) {
                                     EXPECT_EQ(v.step, observed);
                                     EXPECT_EQ(v.frame->width, 640);
                                     EXPECT_EQ(v.frame->height, 480);
                                     ++observed;
                                   })
                  .ok());
  EXPECT_TRUE(r.navigator_error.ok()) << r.navigator_error.message();
  EXPECT_EQ(observed, r.actions);
  ASSERT_EQ(r.recorded.steps.size(), static_cast<std::size_t>(r.actions) + 1);
  EXPECT_EQ(r.recorded.steps.back().action, Action::kStop);
  EXPECT_EQ(r.final_state, runtime::NavState::kStop);
  EXPECT_TRUE(r.target_accepted);
  // The opening panoramic sweep: the first actions turn left in place.
  for (int i = 1; i <= 6; ++i) EXPECT_EQ(r.recorded.steps[i].action, Action::kTurnLeft) << i;

  // Scored by the sim's own ScoreEpisode on the recorded trajectory ...
  EpisodeMetrics m;
  ASSERT_TRUE(ScoreEpisode(world->grid(), e, r.recorded, &m).ok());
  EXPECT_TRUE(m.called_stop);
  EXPECT_TRUE(m.success) << "ended " << m.final_view_point_distance << " m from a view point";
  EXPECT_GT(m.spl, 0.0);
  // ... and the closed-loop scoring agrees on the common metrics and fills the rest.
  EXPECT_EQ(r.metrics.success, m.success);
  EXPECT_NEAR(r.metrics.spl, m.spl, 1e-12);
  EXPECT_NEAR(r.metrics.dtg, m.dtg, 1e-12);
  EXPECT_TRUE(r.metrics.ecr.defined());
  EXPECT_GT(r.metrics.ecr.value, 0.0);
  EXPECT_TRUE(r.metrics.rrr.defined());

  // Ground truth, independently: the final position is within the success distance of a view
  // point of a goal instance, and that instance is a plant.
  const Eigen::Vector2d end = r.recorded.steps.back().state.position;
  double best = std::numeric_limits<double>::infinity();
  for (const GoalInstance& g : e.goals) {
    EXPECT_EQ(g.category, "plant");
    for (const Eigen::Vector2d& v : g.view_points) best = std::min(best, (v - end).norm());
  }
  EXPECT_LE(best, EpisodeMetricsOptions{}.success_distance);
  EXPECT_TRUE(world->grid().Navigable(end.x(), end.y()));
}

TEST(Benchmark, ResultsDoNotDependOnTheNumberOfWorkers) {
  // Four short episodes in three houses, on one worker and on two (the second run hands the
  // episodes to the workers in whatever order they finish).
  std::vector<Episode> eps;
  for (const auto& [house, index] : std::vector<std::pair<uint32_t, int>>{
           {100000, 3}, {100001, 0}, {100002, 2}, {kHouse, kEpisode}}) {
    const std::vector<Episode> h = HouseEpisodes(house, index + 1);
    ASSERT_GT(h.size(), static_cast<std::size_t>(index));
    eps.push_back(h[index]);
  }
  BenchmarkOptions options;
  options.navigator = NearestOptions();
  BenchmarkResult one, two;
  options.jobs = 1;
  ASSERT_TRUE(RunBenchmark(eps, options, &one).ok());
  options.jobs = 2;
  ASSERT_TRUE(RunBenchmark(eps, options, &two).ok());
  ASSERT_EQ(one.episodes.size(), eps.size());
  ASSERT_EQ(two.episodes.size(), eps.size());
  for (std::size_t i = 0; i < eps.size(); ++i) {
    const BenchmarkEpisode &a = one.episodes[i], &b = two.episodes[i];
    EXPECT_EQ(a.episode_id, eps[i].episode_id);
    EXPECT_EQ(b.episode_id, eps[i].episode_id);
    EXPECT_EQ(a.actions, b.actions) << a.episode_id;
    EXPECT_EQ(a.decisions, b.decisions) << a.episode_id;
    EXPECT_EQ(a.metrics.success, b.metrics.success) << a.episode_id;
    EXPECT_DOUBLE_EQ(a.metrics.spl, b.metrics.spl) << a.episode_id;
    EXPECT_DOUBLE_EQ(a.metrics.path_length, b.metrics.path_length) << a.episode_id;
  }
  EXPECT_DOUBLE_EQ(one.aggregate.success_rate, two.aggregate.success_rate);
  EXPECT_EQ(one.latency[runtime::LatencyModule::kMapUpdate].count,
            two.latency[runtime::LatencyModule::kMapUpdate].count);
}

TEST(Benchmark, AggregateIsTheMeanOfItsEpisodes) {
  // Two short episodes on two workers, with the video and map outputs.
  std::vector<Episode> eps = HouseEpisodes(kHouse, kEpisode + 1);
  ASSERT_GT(eps.size(), static_cast<std::size_t>(kEpisode));
  std::vector<Episode> two = {eps[kEpisode], eps[kEpisode]};
  two[1].episode_id += "_copy";
  const std::vector<Episode> others = HouseEpisodes(100000, 4);
  ASSERT_GE(others.size(), 4u);
  two[0] = others[3];  // a chair 1.3 m away (another house: the workers switch worlds)

  BenchmarkRequest req;
  req.config = kConfig;
  req.selector = "nearest";
  req.jobs = 2;
  req.out_dir = (std::filesystem::path(::testing::TempDir()) / "intentnav_bench_test").string();
  req.video_episodes = 1;
  std::filesystem::remove_all(req.out_dir);
  BenchmarkOptions options;
  std::vector<Episode> prepared;
  req.houses = 1;  // generated episodes, unused below: the test runs `two`
  req.episodes_per_house = 1;
  ASSERT_TRUE(PrepareBenchmark(req, &options, &prepared).ok());
  EXPECT_EQ(prepared.size(), 1u);
  EXPECT_EQ(options.navigator.selection.selector, "nearest");
  EXPECT_EQ(options.jobs, 2);

  BenchmarkResult r;
  int progress_calls = 0;
  ASSERT_TRUE(RunBenchmark(two, options, &r, [&](const BenchmarkProgress& p) {
                ++progress_calls;
                EXPECT_EQ(p.total, 2);
                EXPECT_EQ(p.done, progress_calls);
              }).ok());
  EXPECT_EQ(progress_calls, 2);
  ASSERT_EQ(r.episodes.size(), 2u);
  EXPECT_EQ(r.episodes[0].episode_id, two[0].episode_id);  // input order
  EXPECT_EQ(r.episodes[1].episode_id, two[1].episode_id);
  EXPECT_EQ(r.jobs, 2);

  double sr = 0, spl = 0, soft = 0, dtg = 0, ecr = 0, actions = 0;
  for (const BenchmarkEpisode& e : r.episodes) {
    EXPECT_TRUE(e.error.empty()) << e.error;
    ASSERT_TRUE(std::isfinite(e.metrics.dtg));
    sr += e.metrics.success ? 1.0 : 0.0;
    spl += e.metrics.spl;
    soft += e.metrics.soft_spl;
    dtg += e.metrics.dtg;
    ASSERT_TRUE(e.metrics.ecr.defined());
    ecr += e.metrics.ecr.value;
    actions += e.actions;
  }
  const AggregateMetrics& a = r.aggregate;
  EXPECT_EQ(a.episodes, 2);
  EXPECT_NEAR(a.success_rate, 100.0 * sr / 2, 1e-9);
  EXPECT_NEAR(a.spl, 100.0 * spl / 2, 1e-9);
  EXPECT_NEAR(a.soft_spl, 100.0 * soft / 2, 1e-9);
  EXPECT_NEAR(a.dtg, dtg / 2, 1e-9);
  EXPECT_NEAR(a.ecr, ecr / 2, 1e-9);
  EXPECT_NEAR(r.mean_actions, actions / 2, 1e-9);

  // Every episode's end is classified, consistently with its metrics, and counted once.
  EXPECT_EQ(r.ends.episodes, 2);
  int32_t counted = 0;
  for (int32_t n : r.ends.ends) counted += n;
  EXPECT_EQ(counted, 2);
  EXPECT_EQ(r.ends.ends[static_cast<int>(EpisodeEnd::kSuccess)], static_cast<int32_t>(sr));
  for (const BenchmarkEpisode& e : r.episodes) {
    EXPECT_EQ(e.outcome.end == EpisodeEnd::kSuccess, e.metrics.success) << e.episode_id;
    EXPECT_EQ(r.ends.goals.at(e.object_category).episodes,
              e.object_category == r.episodes[0].object_category &&
                      e.object_category == r.episodes[1].object_category
                  ? 2
                  : 1);
  }

  // Latency pooled over both workers' navigators: one map update per rendered frame.
  EXPECT_GT(r.sim_render.count, 0u);
  EXPECT_EQ(r.latency[runtime::LatencyModule::kMapUpdate].count, r.sim_render.count);
  EXPECT_GT(r.latency[runtime::LatencyModule::kCycle].count, 0u);
  EXPECT_GT(r.latency[runtime::LatencyModule::kCycle].mean_ms, 0.0);

  // Files: a non-empty video of the first episode, a map of each, results.json.
  ASSERT_FALSE(r.episodes[0].video.empty());
  EXPECT_GT(std::filesystem::file_size(r.episodes[0].video), 1000u);
  EXPECT_TRUE(r.episodes[1].video.empty());
  for (const BenchmarkEpisode& e : r.episodes) {
    ASSERT_FALSE(e.map_png.empty());
    EXPECT_GT(std::filesystem::file_size(e.map_png), 1000u);
  }
  const std::string json = (std::filesystem::path(req.out_dir) / "results.json").string();
  ASSERT_TRUE(WriteBenchmarkJson(r, &req, json).ok());
  EXPECT_GT(std::filesystem::file_size(json), 500u);
  EXPECT_NE(FormatResultsTable(r).find("| nearest | 2 |"), std::string::npos);
  EXPECT_NE(FormatFailureTable(r.ends).find("how the 2 episodes ended"), std::string::npos);
  std::ifstream in(json);
  const nlohmann::json root = nlohmann::json::parse(in);
  EXPECT_EQ(root["ends"]["episodes"], 2);
  EXPECT_EQ(root["episodes"][0]["end"]["class"], EpisodeEndName(r.episodes[0].outcome.end));
  EXPECT_EQ(root["ends"]["counts"]["success"], static_cast<int32_t>(sr));
  std::filesystem::remove_all(req.out_dir);
}

// A selector far slower than the closed loop's wait: picks the first candidate after `delay`.
class SlowSelector final : public policy::Selector {
 public:
  explicit SlowSelector(double delay) : delay_(delay) {}
  const char* name() const override { return "slow"; }
  Status Select(const policy::SelectorInput& in, std::vector<double>* p) override {
    std::this_thread::sleep_for(std::chrono::duration<double>(delay_));
    p->assign(in.candidates.size(), 0.0);
    if (!p->empty()) (*p)[0] = 1.0;
    return Status::Ok();
  }

 private:
  double delay_;
};

TEST(Benchmark, WaitsPastTheDecisionTimeoutAreCountedAndReported) {
  std::vector<Episode> eps = HouseEpisodes(kHouse, kEpisode + 1);
  ASSERT_GT(eps.size(), static_cast<std::size_t>(kEpisode));
  std::vector<Episode> one = {eps[kEpisode]};
  one[0].max_actions = 40;
  BenchmarkOptions o;
  o.navigator = NearestOptions();
  // Past selection.timeout (2 s of sim time) the navigator's watchdog hands the decision to
  // the fallback, so the episode goes on.
  o.navigator.selection.fallback = "nearest";
  o.hooks = [](const Episode&, HouseWorld*, EpisodeHooks* h) {
    h->selector = std::make_unique<SlowSelector>(0.2);
    return Status::Ok();
  };
  // 1 ms of wall time is far less than the selector's 200 ms: every wait for one runs out.
  o.closed_loop.decision_timeout = 0.001;
  BenchmarkResult slow;
  ASSERT_TRUE(RunBenchmark(one, o, &slow).ok());
  ASSERT_EQ(slow.episodes.size(), 1u);
  EXPECT_EQ(slow.episodes[0].error, "");
  EXPECT_GT(slow.episodes[0].decisions, 0);
  EXPECT_GT(slow.episodes[0].decision_timeouts, 0);
  EXPECT_EQ(slow.decision_timeouts, slow.episodes[0].decision_timeouts);
  EXPECT_NE(FormatResultsTable(slow).find("warning: "), std::string::npos);
  const std::filesystem::path json =
      std::filesystem::path(::testing::TempDir()) / "intentnav_bench_timeouts.json";
  ASSERT_TRUE(WriteBenchmarkJson(slow, nullptr, json.string()).ok());
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("decision_timeouts").get<int>(), slow.decision_timeouts);
  EXPECT_EQ(j.at("episodes").at(0).at("decision_timeouts").get<int>(),
            slow.episodes[0].decision_timeouts);
  std::filesystem::remove(json);

  // Waiting long enough, the same selector never runs out and nothing is reported.
  o.closed_loop.decision_timeout = 30.0;
  BenchmarkResult patient;
  ASSERT_TRUE(RunBenchmark(one, o, &patient).ok());
  EXPECT_EQ(patient.episodes[0].error, "");
  EXPECT_GT(patient.episodes[0].decisions, 0);
  EXPECT_EQ(patient.decision_timeouts, 0);
  EXPECT_EQ(patient.episodes[0].decision_timeouts, 0);
  EXPECT_EQ(FormatResultsTable(patient).find("warning: "), std::string::npos);
}

TEST(Benchmark, PoolingLatencyMatchesTheSamples) {
  const std::vector<double> a = {1.0, 2.0, 3.0, 10.0}, b = {4.0, 5.0};
  std::vector<double> all = a;
  all.insert(all.end(), b.begin(), b.end());
  const runtime::LatencySummary pooled = PoolLatency({SummariseSamples(a), SummariseSamples(b)});
  const runtime::LatencySummary direct = SummariseSamples(all);
  EXPECT_EQ(pooled.count, 6u);
  EXPECT_NEAR(pooled.mean_ms, direct.mean_ms, 1e-12);
  EXPECT_NEAR(pooled.std_ms, direct.std_ms, 1e-12);
  EXPECT_DOUBLE_EQ(pooled.max_ms, 10.0);
  EXPECT_DOUBLE_EQ(direct.median_ms, 3.5);
}

TEST(Benchmark, BadInputsAreErrorsNotAborts) {
  BenchmarkOptions options;
  std::vector<Episode> eps;
  BenchmarkRequest req;
  req.houses = 1;
  req.episodes_per_house = 1;

  BenchmarkRequest bad = req;
  bad.selector = "greedy";  // no such module
  Status s = PrepareBenchmark(bad, &options, &eps);
  EXPECT_EQ(s.code(), StatusCode::kModuleNotFound);
  EXPECT_NE(s.message().find("greedy"), std::string::npos);
  bad.selector = "Greedy!";  // not even a module name
  s = PrepareBenchmark(bad, &options, &eps);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);

  bad = req;
  bad.episodes_file = "/nonexistent/intentnav/episodes.json";
  s = PrepareBenchmark(bad, &options, &eps);
  EXPECT_EQ(s.code(), StatusCode::kIo);
  EXPECT_NE(s.message().find("/nonexistent/intentnav/episodes.json"), std::string::npos);

  bad = req;
  bad.config = "/nonexistent/intentnav/habitat_sim.yaml";
  EXPECT_FALSE(PrepareBenchmark(bad, &options, &eps).ok());

  bad = req;
  bad.split = "validation";
  EXPECT_EQ(PrepareBenchmark(bad, &options, &eps).code(), StatusCode::kInvalidArgument);

  bad = req;
  bad.jobs = 0;
  EXPECT_EQ(PrepareBenchmark(bad, &options, &eps).code(), StatusCode::kInvalidArgument);

  bad = req;
  bad.step_seconds = 0.0;
  EXPECT_EQ(PrepareBenchmark(bad, &options, &eps).code(), StatusCode::kInvalidArgument);

  EXPECT_TRUE(eps.empty());  // outputs untouched on error
  EXPECT_EQ(RunBenchmark({}, options, nullptr).code(), StatusCode::kNullArgument);
  BenchmarkResult r;
  EXPECT_EQ(RunBenchmark({}, options, &r).code(), StatusCode::kInvalidArgument);

  // An episode whose house is not the world's is refused before anything runs.
  std::unique_ptr<runtime::Navigator> nav;
  ASSERT_TRUE(runtime::Navigator::Create(runtime::NavigatorOptions{}, &nav).ok());
  std::unique_ptr<HouseWorld> world;
  ASSERT_TRUE(HouseWorld::Create(100000, AgentBody{}, &world).ok());
  Episode other = HouseEpisodes(100001, 1).at(0);
  ClosedLoopResult cr;
  EXPECT_EQ(RunClosedLoopEpisode(nav.get(), world.get(), other, ClosedLoopOptions{}, &cr).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(RunClosedLoopEpisode(nullptr, world.get(), other, ClosedLoopOptions{}, &cr).code(),
            StatusCode::kNullArgument);
  // A goal the navigator does not know.
  Episode unknown = HouseEpisodes(100000, 1).at(0);
  unknown.object_category = "unicorn";
  EXPECT_FALSE(
      RunClosedLoopEpisode(nav.get(), world.get(), unknown, ClosedLoopOptions{}, &cr).ok());
}

}  // namespace
}  // namespace intentnav::sim
