// Frontier-based Human-Intent Labeling, the demonstrator and the training corpus: the three
// label strategies on analytic scenes (an open floor where geodesic = Euclidean), then the
// whole path on the simulator's truth: a demonstration in a generated house, replayed and
// labelled through the SDK, written as a corpus shard whose files agree with each other.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "intentnav/config/yaml_config.h"
#include "intentnav/sim/benchmark/benchmark.h"
#include "intentnav/sim/episodes/episode_runner.h"
#include "intentnav/sim/training/demonstrator.h"
#include "intentnav/sim/training/intent_labeling.h"
#include "intentnav/sim/training/training_corpus.h"
#include "intentnav/sim/world/house.h"
#include "intentnav/target/objectnav_categories.h"

namespace intentnav::sim {
namespace {

// 10 m x 10 m of open floor centred on the origin.
WorldGrid OpenFloor() {
  WorldGrid g;
  g.navigable.resolution = g.occupancy.resolution = 0.05;
  g.navigable.window = g.occupancy.window = map::CellRect{-100, -100, 200, 200};
  g.navigable.cells.assign(200 * 200, 255);
  g.occupancy.cells.assign(200 * 200, 0);
  return g;
}

candidates::Candidate Frontier(double x, double y) {
  candidates::Candidate c;
  c.world = {x, y};
  return c;
}

// The agent walks from the origin along +x towards frontier A at (3, 0), which is explored
// away after its fourth step; B at (-3, 0) stays a frontier throughout.
LabelingStep WalkTowardsA(int steps) {
  LabelingStep s;
  s.agent = {0.0, 0.0};
  s.yaw = M_PI;  // facing B: pose-heading matching gets this one wrong
  s.candidates = {Frontier(3.0, 0.0), Frontier(-3.0, 0.0)};
  for (int k = 0; k <= steps; ++k) {
    s.positions.emplace_back(0.25 * k, 0.0);
    if (k < steps) s.forward.push_back(true);
    std::vector<Eigen::Vector2d> f = {{-3.0, 0.0}};
    if (k < 4) f.emplace_back(3.0, 0.0);
    s.future_frontiers.push_back(f);
  }
  return s;
}

TEST(IntentLabeling, PoseHeadingPicksTheFrontierAhead) {
  LabelingStep s = WalkTowardsA(8);
  EXPECT_EQ(PoseHeadingLabel(s), 1);  // facing -x
  s.yaw = 0.2;
  EXPECT_EQ(PoseHeadingLabel(s), 0);
}

TEST(IntentLabeling, FutureTrajectoryPicksThePathTheDemonstratorWalked) {
  const WorldGrid g = OpenFloor();
  int32_t label = -1;
  ASSERT_TRUE(FutureTrajectoryLabel(g, WalkTowardsA(8), IntentLabelingOptions{}, &label).ok());
  EXPECT_EQ(label, 0);
}

TEST(IntentLabeling, FrontierCollapsePicksTheFrontierThatDisappeared) {
  const WorldGrid g = OpenFloor();
  int32_t label = -1, pivot = -1;
  bool fallback = true;
  IntentLabelingOptions o;
  ASSERT_TRUE(FrontierCollapseLabel(g, WalkTowardsA(10), o, &label, &fallback, &pivot).ok());
  EXPECT_EQ(label, 0);
  EXPECT_FALSE(fallback);
  // A vanished after step 3, but the pivot comes only after K = 6 forward moves.
  EXPECT_EQ(pivot, o.forward_moves);
  o.forward_moves = 2;
  ASSERT_TRUE(FrontierCollapseLabel(g, WalkTowardsA(10), o, &label, &fallback, &pivot).ok());
  EXPECT_EQ(pivot, 4);  // the first step whose frontier set lost A (d(A, F) = 6 m > sigma_evo)
}

TEST(IntentLabeling, FrontierCollapseFallsBackWhenNothingCollapses) {
  const WorldGrid g = OpenFloor();
  LabelingStep s = WalkTowardsA(10);
  for (auto& f : s.future_frontiers) f = {{3.0, 0.0}, {-3.0, 0.0}};
  int32_t label = -1, pivot = -1;
  bool fallback = false;
  ASSERT_TRUE(FrontierCollapseLabel(g, s, IntentLabelingOptions{}, &label, &fallback, &pivot).ok());
  EXPECT_TRUE(fallback);
  EXPECT_EQ(pivot, 10);  // advanced to the end of the replay looking for a change
  EXPECT_EQ(label, 0);   // strategy 1: the walk went towards A
}

TEST(IntentLabeling, BadInputIsAnError) {
  const WorldGrid g = OpenFloor();
  int32_t label = 0;
  bool fallback = false;
  LabelingStep s = WalkTowardsA(4);
  s.future_frontiers.pop_back();
  EXPECT_EQ(FrontierCollapseLabel(g, s, IntentLabelingOptions{}, &label, &fallback).code(),
            StatusCode::kSizeMismatch);
  IntentLabelingOptions o;
  o.sigma_evo = 0.0;
  EXPECT_EQ(FutureTrajectoryLabel(g, WalkTowardsA(4), o, &label).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(FutureTrajectoryLabel(g, WalkTowardsA(4), IntentLabelingOptions{}, nullptr).code(),
            StatusCode::kNullArgument);
  LabelingStep none = WalkTowardsA(4);
  none.candidates.clear();
  EXPECT_EQ(FutureTrajectoryLabel(g, none, IntentLabelingOptions{}, &label).code(),
            StatusCode::kInvalidArgument);
  DemonstratorOptions d;
  d.temperature = 0.0;
  EXPECT_EQ(ValidateDemonstratorOptions(d).code(), StatusCode::kInvalidArgument);
}

TEST(ReferenceReplay, ReadsHabitatWebFiles) {
  // Habitat-Web's own convention: y up, the agent looks along -z at the identity rotation,
  // quaternions [x, y, z, w], lower-case actions, sensor_data present.
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "intentnav_habitat_web_replay.json";
  const double h = std::sqrt(0.5);
  std::ofstream(path) << R"({"episodes": [{"episode_id": "7", "scene_id": "mp3d/x/x.glb",
      "object_category": "chair", "start_position": [1.0, 0.1, -2.0],
      "start_rotation": [0, 0, 0, 1], "reference_replay": [
      {"action": "STOP", "agent_state": {"position": [1.0, 0.1, -2.0], "rotation": [0, 0, 0, 1],
                                         "sensor_data": {}}},
      {"action": "turn_left", "agent_state": {"position": [1.0, 0.1, -2.0],
                                              "rotation": [0, )"
                      << h << ", 0, " << h << R"(]}},
      {"action": "LOOK_UP", "agent_state": {"position": [1.0, 0.1, -2.0],
                                            "rotation": [0, )"
                      << h << ", 0, " << h << R"(]}}]}]})";
  std::vector<RecordedEpisode> eps;
  ASSERT_TRUE(LoadReferenceReplay(path.string(), &eps).ok());
  ASSERT_EQ(eps.size(), 1u);
  ASSERT_EQ(eps[0].steps.size(), 3u);
  EXPECT_NEAR(eps[0].steps[0].state.position.x(), 1.0, 1e-12);
  EXPECT_NEAR(eps[0].steps[0].state.position.y(), 2.0, 1e-12);  // y = -z_habitat
  EXPECT_NEAR(eps[0].steps[0].state.yaw, M_PI / 2, 1e-12);      // -z_habitat is the SDK's +y
  EXPECT_EQ(eps[0].steps[1].action, Action::kTurnLeft);
  EXPECT_NEAR(std::abs(eps[0].steps[1].state.yaw), M_PI, 1e-9);  // a left turn of 90 deg
  EXPECT_EQ(eps[0].steps[2].action, Action::kLookUp);
  std::filesystem::remove(path);
}

runtime::NavigatorOptions SimOptions() {
  runtime::NavigatorOptions o;
  EXPECT_TRUE(
      config::LoadNavigatorOptionsFile(std::string(INTENTNAV_CONFIG_DIR) + "/habitat_sim.yaml", &o)
          .ok());
  return o;
}

// Val house 100003, episode 1: a plant about 2 m from the start (test_closed_loop.cpp).
struct DemoRun {
  Episode episode;
  BenchmarkResult result;
};

DemoRun RunDemonstrator(uint32_t seed, std::size_t episode = 1) {
  DemoRun run;
  std::vector<Episode> eps;
  EXPECT_TRUE(GenerateEpisodes(GenerateHouse(100003), 4, 0, EpisodeOptions{}, &eps).ok());
  run.episode = eps.at(episode);
  BenchmarkOptions o;
  o.navigator = DemonstratorNavigatorOptions(SimOptions());
  o.keep_recordings = true;
  o.policy_name = "demonstrator";
  o.hooks = [seed](const Episode& e, HouseWorld* w, EpisodeHooks* h) {
    return MakeDemonstrator(&w->house(), e, DemonstratorOptions{}, seed, h);
  };
  EXPECT_TRUE(RunBenchmark({run.episode}, o, &run.result).ok());
  return run;
}

TEST(Demonstrator, FindsANearbyGoalDeterministicallyWithActionsOnly) {
  const DemoRun a = RunDemonstrator(7), b = RunDemonstrator(7);
  ASSERT_EQ(a.result.episodes.size(), 1u);
  const BenchmarkEpisode& e = a.result.episodes[0];
  EXPECT_TRUE(e.metrics.success);
  EXPECT_EQ(a.result.selector, "demonstrator");
  const RecordedEpisode& r = e.recorded;
  ASSERT_EQ(r.steps.size(), b.result.episodes[0].recorded.steps.size());
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    EXPECT_EQ(r.steps[i].action, b.result.episodes[0].recorded.steps[i].action) << i;
    EXPECT_EQ(r.steps[i].state.position, b.result.episodes[0].recorded.steps[i].state.position);
  }
  // Only Habitat's low-level actions, and the recording scores as the run did.
  for (std::size_t i = 1; i < r.steps.size(); ++i) EXPECT_NE(r.steps[i].action, Action::kOther);
  std::unique_ptr<HouseWorld> world;
  ASSERT_TRUE(HouseWorld::Create(100003, AgentBody{}, &world).ok());
  EpisodeMetrics m;
  ASSERT_TRUE(ScoreEpisode(world->grid(), a.episode, r, &m).ok());
  EXPECT_TRUE(m.success);
  EXPECT_NEAR(m.spl, e.metrics.spl, 1e-9);
}

TEST(Demonstrator, PrefersRoomsWhereTheGoalIsLikely) {
  // Two frontiers at the same distance, one in a bedroom and one in a bathroom: looking for a
  // bed, a person heads for the bedroom nearly always (prior 2 vs 0).
  const House h = GenerateHouse(100003);
  Eigen::Vector2d bedroom = Eigen::Vector2d::Constant(NAN), bathroom = bedroom;
  for (const Room& room : h.rooms) {
    const GridCell c = room.cells.front();
    const Eigen::Vector2d centre((c.i + 0.5) * h.cell_size, (c.j + 0.5) * h.cell_size);
    if (room.type == RoomType::kBedroom && !bedroom.allFinite()) bedroom = centre;
    if (room.type == RoomType::kBathroom && !bathroom.allFinite()) bathroom = centre;
  }
  if (!bedroom.allFinite() || !bathroom.allFinite()) GTEST_SKIP() << "house lacks the rooms";
  ASSERT_EQ(ObjectRoomPrior("bed", h.rooms[h.RoomAt(bedroom)].type), 2);
  ASSERT_EQ(ObjectRoomPrior("bed", h.rooms[h.RoomAt(bathroom)].type), 0);
  Episode e;
  e.episode_id = "prior";
  e.house_seed = h.seed;
  e.object_category = "bed";
  int bedroom_picks = 0;
  for (uint32_t seed = 0; seed < 100; ++seed) {
    EpisodeHooks hooks;
    ASSERT_TRUE(MakeDemonstrator(&h, e, DemonstratorOptions{}, seed, &hooks).ok());
    policy::SelectorInput in;
    in.goal = "bed";
    in.agent = 0.5 * (bedroom + bathroom);
    for (const Eigen::Vector2d& p : {bedroom, bathroom}) {
      policy::SelectorCandidate c;
      c.world = p;
      c.geodesic = 4.0;
      in.candidates.push_back(c);
    }
    std::vector<double> p;
    ASSERT_TRUE(hooks.selector->Select(in, &p).ok());
    ASSERT_EQ(p.size(), 2u);
    EXPECT_DOUBLE_EQ(p[0] + p[1], 1.0);
    bedroom_picks += p[0] > 0.5 ? 1 : 0;
  }
  EXPECT_GE(bedroom_picks, 95);
  EXPECT_LE(bedroom_picks, 100);
}

TEST(IntentLabeling, DemonstrationBecomesAConsistentCorpusShard) {
  const DemoRun run = RunDemonstrator(7);
  ASSERT_TRUE(run.result.episodes.at(0).metrics.success);
  const RecordedEpisode& demo = run.result.episodes[0].recorded;
  // Through the reference_replay file, as the CLI does.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "intentnav_test_corpus";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(SaveReferenceReplay((dir / "demos.json").string(), {demo}).ok());
  std::vector<RecordedEpisode> loaded;
  ASSERT_TRUE(LoadReferenceReplay((dir / "demos.json").string(), &loaded).ok());
  ASSERT_EQ(loaded.size(), 1u);

  std::unique_ptr<HouseWorld> world;
  ASSERT_TRUE(HouseWorld::Create(100003, AgentBody{}, &world).ok());
  IntentLabelingOptions lo;
  lo.every = 1;
  LabeledEpisode labeled;
  ASSERT_TRUE(LabelDemonstration(loaded[0], run.episode, world.get(), SimOptions(),
                                 ClosedLoopOptions{}, lo, &labeled)
                  .ok());
  ASSERT_TRUE(labeled.dropped.empty()) << labeled.dropped;
  ASSERT_FALSE(labeled.samples.empty());
  EXPECT_LE(labeled.samples.size(), static_cast<std::size_t>(labeled.replay_steps - 12));
  // The demonstrator's followed waypoint survives the file (the intent labels themselves are
  // checked in TheRecordedIntentLabelsTheFrontierBeingFollowed: this episode has target steps
  // only, which never get one).
  int recorded = 0;
  for (std::size_t i = 0; i < demo.steps.size(); ++i) {
    ASSERT_EQ(loaded[0].steps[i].intent.has_value(), demo.steps[i].intent.has_value()) << i;
    if (demo.steps[i].intent) {
      ++recorded;
      EXPECT_NEAR((*loaded[0].steps[i].intent - *demo.steps[i].intent).norm(), 0.0, 1e-9);
    }
  }
  EXPECT_GT(recorded, static_cast<int>(demo.steps.size()) / 2);
  int target_steps = 0, intent_steps = 0;
  for (const LabeledSample& s : labeled.samples) {
    intent_steps += s.intent_label >= 0 ? 1 : 0;
    if (s.target_step) {
      EXPECT_EQ(s.intent_label, -1);
    }
    EXPECT_GE(s.step, lo.sweep_steps);
    ASSERT_EQ(s.image_ids.size(), s.candidates.size());
    EXPECT_EQ(s.bev.rows, 448);
    EXPECT_NE(s.prompt.find("search for and navigate to **plant**"), std::string::npos);
    for (int k = 0; k < kNumLabelStrategies; ++k) {
      EXPECT_GE(s.labels[k], 0);
      EXPECT_LT(s.labels[k], static_cast<int32_t>(s.candidates.size()));
      EXPECT_EQ(s.candidates[s.labels[k]].type == policy::CandidateType::kTarget, s.target_step);
    }
    target_steps += s.target_step ? 1 : 0;
    // Every candidate knows how far it is from where the agent has been: never farther than
    // from where the agent stands now (its current position is on the trajectory, up to the
    // 0.1 m spacing of stored points, plus pose noise). The room is the house's truth.
    ASSERT_EQ(s.rooms.size(), s.candidates.size());
    for (std::size_t c = 0; c < s.candidates.size(); ++c) {
      const candidates::Candidate& cd = s.candidates[c];
      ASSERT_TRUE(std::isfinite(cd.trajectory_distance));
      EXPECT_GE(cd.trajectory_distance, 0.0);
      EXPECT_LE(cd.trajectory_distance, (cd.world - s.agent).norm() + 0.15);
      const int32_t r = world->house().RoomAt(cd.world);
      EXPECT_EQ(s.rooms[c], r < 0 ? -1 : static_cast<int32_t>(world->house().rooms[r].type));
    }
  }
  // The demonstration ends at the plant: the last samples see the verified target.
  EXPECT_GT(target_steps, 0);
  EXPECT_TRUE(labeled.samples.back().target_step);

  CorpusWriter w;
  CorpusWriterOptions wo;
  wo.chat = true;
  ASSERT_TRUE(w.Open((dir / "shard").string(), wo).ok());
  ASSERT_TRUE(w.Add(labeled).ok());
  LabeledEpisode dropped;
  dropped.dropped = "unsuccessful";
  ASSERT_TRUE(w.Add(dropped).ok());
  ASSERT_TRUE(w.Close().ok());
  EXPECT_EQ(w.stats().episodes, 2);
  EXPECT_EQ(w.stats().kept, 1);
  EXPECT_EQ(w.stats().dropped.at("unsuccessful"), 1);
  EXPECT_EQ(w.stats().images, static_cast<int64_t>(labeled.images.size()));
  EXPECT_EQ(w.stats().intent_steps, intent_steps);  // this short episode: target steps only
  EXPECT_LE(w.stats().intent_agree_2, w.stats().intent_steps);
  // Frame ids restart with every episode's navigator: a second episode gets its own rows.
  CorpusWriter twice;
  ASSERT_TRUE(twice.Open((dir / "twice").string(), CorpusWriterOptions{}).ok());
  ASSERT_TRUE(twice.Add(labeled).ok());
  ASSERT_TRUE(twice.Add(labeled).ok());
  ASSERT_TRUE(twice.Close().ok());
  EXPECT_EQ(twice.stats().images, 2 * static_cast<int64_t>(labeled.images.size()));

  nlohmann::json shard;
  std::ifstream(dir / "shard" / "shard.json") >> shard;
  EXPECT_EQ(shard["format"], "intentnav-corpus/1");
  ASSERT_EQ(shard["room_types"].size(), static_cast<std::size_t>(kNumRoomTypes));
  EXPECT_EQ(shard["room_types"][0], "kitchen");
  const int64_t n = shard["samples"], m = shard["images"];
  EXPECT_EQ(n, static_cast<int64_t>(labeled.samples.size()));
  EXPECT_EQ(std::filesystem::file_size(dir / "shard" / "bev.u8"),
            static_cast<uintmax_t>(n) * 64 * 64 * 3);
  EXPECT_EQ(std::filesystem::file_size(dir / "shard" / "ego.u8"),
            static_cast<uintmax_t>(m) * 32 * 32 * 3);
  std::ifstream samples(dir / "shard" / "samples.jsonl");
  std::ifstream chat(dir / "shard" / "chat.jsonl");
  std::string line, chat_line;
  int64_t k = 0;
  while (std::getline(samples, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    EXPECT_EQ(j["sample"], k);
    const auto& c = j["candidates"];
    ASSERT_EQ(c.size(), labeled.samples[k].candidates.size());
    for (std::size_t ci = 0; ci < c.size(); ++ci) {
      const auto& jc = c[ci];
      EXPECT_DOUBLE_EQ(jc["trajectory_distance"].get<double>(),
                       labeled.samples[k].candidates[ci].trajectory_distance);
      const int32_t room = labeled.samples[k].rooms[ci];
      if (room >= 0)
        EXPECT_EQ(jc["room"], RoomTypeName(static_cast<RoomType>(room)));
      else
        EXPECT_TRUE(jc["room"].is_null());
      EXPECT_LT(jc["image"].get<int64_t>(), m);
      if (jc["image"].get<int64_t>() >= 0)
        EXPECT_TRUE(std::filesystem::exists(dir / "shard" / jc["image_file"].get<std::string>()));
    }
    EXPECT_EQ(j["labels"]["2"], labeled.samples[k].labels[2]);
    if (labeled.samples[k].intent_label >= 0) {
      EXPECT_EQ(j["intent_label"], labeled.samples[k].intent_label);
    } else {
      EXPECT_TRUE(j["intent_label"].is_null());
    }
    ASSERT_TRUE(std::getline(chat, chat_line));
    const nlohmann::json cj = nlohmann::json::parse(chat_line);
    EXPECT_EQ(cj["conversations"][1]["value"],
              "<id_" + std::to_string(labeled.samples[k].labels[2]) + ">");
    EXPECT_EQ(cj["conversations"][0]["value"], labeled.samples[k].prompt);
    ++k;
  }
  EXPECT_EQ(k, n);

  // An unsuccessful demonstration (cut before it reached the goal) is filtered, not labelled.
  RecordedEpisode cut = loaded[0];
  cut.steps.resize(cut.steps.size() / 3);
  cut.steps.push_back({Action::kStop, cut.steps.back().state, std::nullopt});
  LabeledEpisode none;
  ASSERT_TRUE(LabelDemonstration(cut, run.episode, world.get(), SimOptions(), ClosedLoopOptions{},
                                 lo, &none)
                  .ok());
  EXPECT_EQ(none.dropped, "unsuccessful");
  // A recorded state the actions do not reproduce is an invalid replay.
  RecordedEpisode bad = loaded[0];
  bad.steps[bad.steps.size() / 2].state.position.x() += 0.3;
  ASSERT_TRUE(LabelDemonstration(bad, run.episode, world.get(), SimOptions(), ClosedLoopOptions{},
                                 lo, &none)
                  .ok());
  EXPECT_EQ(none.dropped.rfind("replay state mismatch", 0), 0u) << none.dropped;
  std::filesystem::remove_all(dir);
}

TEST(IntentLabeling, TheRecordedIntentLabelsTheFrontierBeingFollowed) {
  // An episode with frontier steps: the demonstrator's recorded waypoint names the frontier
  // it was heading for, and the corpus statistics count how often each strategy agrees.
  const DemoRun run = RunDemonstrator(7, 2);
  ASSERT_TRUE(run.result.episodes.at(0).metrics.success);
  std::unique_ptr<HouseWorld> world;
  ASSERT_TRUE(HouseWorld::Create(100003, AgentBody{}, &world).ok());
  IntentLabelingOptions lo;
  lo.every = 2;
  LabeledEpisode labeled;
  ASSERT_TRUE(LabelDemonstration(run.result.episodes[0].recorded, run.episode, world.get(),
                                 SimOptions(), ClosedLoopOptions{}, lo, &labeled)
                  .ok());
  ASSERT_TRUE(labeled.dropped.empty()) << labeled.dropped;
  int64_t frontier_steps = 0, intent_steps = 0, agree[3] = {0, 0, 0};
  for (const LabeledSample& s : labeled.samples) {
    if (s.target_step) {
      EXPECT_EQ(s.intent_label, -1);
      continue;
    }
    ++frontier_steps;
    if (s.intent_label < 0) continue;
    ++intent_steps;
    ASSERT_TRUE(s.intent.has_value());
    ASSERT_LT(s.intent_label, static_cast<int32_t>(s.candidates.size()));
    EXPECT_EQ(s.candidates[s.intent_label].type, policy::CandidateType::kFrontier);
    const double d = (s.candidates[s.intent_label].world - *s.intent).norm();
    EXPECT_LT(d, policy::kFollowedRadius);
    for (const candidates::Candidate& c : s.candidates) {
      if (c.type == policy::CandidateType::kFrontier) {
        EXPECT_GE((c.world - *s.intent).norm(), d);
      }
    }
    for (int k = 0; k < 3; ++k) agree[k] += s.labels[k] == s.intent_label ? 1 : 0;
  }
  EXPECT_GT(frontier_steps, 0);
  EXPECT_GT(intent_steps, frontier_steps / 2);
  CorpusWriter w;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "intentnav_test_intent_corpus";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(w.Open(dir.string(), CorpusWriterOptions{}).ok());
  ASSERT_TRUE(w.Add(labeled).ok());
  ASSERT_TRUE(w.Close().ok());
  EXPECT_EQ(w.stats().intent_steps, intent_steps);
  EXPECT_EQ(w.stats().intent_agree_0, agree[0]);
  EXPECT_EQ(w.stats().intent_agree_1, agree[1]);
  EXPECT_EQ(w.stats().intent_agree_2, agree[2]);
  // stats.json carries them, and an older one without the fields still merges.
  CorpusStats merged;
  ASSERT_TRUE(MergeCorpusStats({dir.string()}, &merged).ok());
  EXPECT_EQ(merged.intent_steps, intent_steps);
  nlohmann::json old;
  std::ifstream(dir / "stats.json") >> old;
  old.erase("intent_steps");
  old.erase("intent_agree_2");
  std::ofstream(dir / "stats.json") << old.dump();
  ASSERT_TRUE(MergeCorpusStats({dir.string()}, &merged).ok());
  EXPECT_EQ(merged.intent_steps, 0);
  EXPECT_EQ(merged.intent_agree_0, agree[0]);
  std::filesystem::remove_all(dir);
}

TEST(IntentLabeling, SamplesDoNotDependOnHowFastTheSelectorAnswers) {
  // The labeller forces a decision at every sampled step. A slow worker (20 ms per selection)
  // leaves the scheduler's own decisions in flight when the forced request comes, which the
  // labeller must wait out: the samples, their labels and their memory frames are then the
  // same as with an instant worker, every sampled step that offers a frontier gives one.
  const DemoRun run = RunDemonstrator(7, 2);
  ASSERT_TRUE(run.result.episodes.at(0).metrics.success);
  LabeledEpisode fast, slow;
  for (const double delay : {0.0, 0.02}) {
    std::unique_ptr<HouseWorld> world;
    ASSERT_TRUE(HouseWorld::Create(100003, AgentBody{}, &world).ok());
    IntentLabelingOptions lo;
    lo.every = 2;
    lo.recorder_delay = delay;
    ASSERT_TRUE(LabelDemonstration(run.result.episodes[0].recorded, run.episode, world.get(),
                                   SimOptions(), ClosedLoopOptions{}, lo,
                                   delay > 0.0 ? &slow : &fast)
                    .ok());
  }
  ASSERT_FALSE(fast.samples.empty());
  ASSERT_EQ(slow.samples.size(), fast.samples.size());
  for (std::size_t i = 0; i < fast.samples.size(); ++i) {
    const LabeledSample &a = fast.samples[i], &b = slow.samples[i];
    EXPECT_EQ(a.step, b.step) << i;
    EXPECT_EQ(a.labels, b.labels) << i;
    EXPECT_EQ(a.image_ids, b.image_ids) << i;
    EXPECT_EQ(a.prompt, b.prompt) << i;
    ASSERT_EQ(a.candidates.size(), b.candidates.size()) << i;
    for (std::size_t c = 0; c < a.candidates.size(); ++c)
      EXPECT_NEAR((a.candidates[c].world - b.candidates[c].world).norm(), 0.0, 1e-12) << i;
  }
  // Consecutive sampled steps are `every` apart unless a step offered no frontier.
  const int32_t sampled = (fast.replay_steps - 12 + 1) / 2;
  EXPECT_GE(static_cast<int32_t>(fast.samples.size()), sampled - 2);
  IntentLabelingOptions bad;
  bad.recorder_delay = -1.0;
  EXPECT_EQ(ValidateIntentLabelingOptions(bad).code(), StatusCode::kInvalidArgument);
}
// A corpus goal id is an index into this list; the trainer and the learned model read the ids
// with the same table.
TEST(TrainingCorpus, CategoriesAreTheObjectNavTable) {
  EXPECT_EQ(CorpusCategories(), target::ObjectNavCategoryNames());
}

}  // namespace
}  // namespace intentnav::sim
