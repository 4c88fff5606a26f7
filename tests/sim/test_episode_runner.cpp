#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "intentnav/sim/episodes/episode_runner.h"
#include "intentnav/sim/world/house.h"

namespace intentnav::sim {
namespace {

struct Fixture {
  House house;
  WorldGrid grid;
  std::vector<Episode> episodes;
};

Fixture Make(uint32_t seed, int n) {
  Fixture f{GenerateHouse(seed), {}, {}};
  EXPECT_TRUE(
      BuildWorldGrid(f.house.scene, f.house.bounds_min, f.house.bounds_max, AgentBody{}, &f.grid)
          .ok());
  EXPECT_TRUE(GenerateEpisodes(f.house, n, 3, EpisodeOptions{}, &f.episodes).ok());
  return f;
}

TEST(EpisodeRunner, OracleReachesEveryGoalWithHighSpl) {
  std::vector<EpisodeMetrics> all;
  for (uint32_t seed = 100010; seed < 100016; ++seed) {
    const Fixture f = Make(seed, 4);
    for (const Episode& e : f.episodes) {
      planning::GeodesicField field;
      ASSERT_TRUE(GoalField(f.grid, e, &field).ok());
      RecordedEpisode rec;
      ASSERT_TRUE(
          RunDiscreteEpisode(f.grid, e, MakeOracleDiscretePolicy(f.grid, field), &rec).ok());
      EXPECT_EQ(rec.steps.front().action, Action::kStop);  // the dummy start
      EXPECT_LE(static_cast<int>(rec.steps.size()), e.max_actions + 1);
      EpisodeMetrics m;
      ASSERT_TRUE(ScoreEpisode(f.grid, e, rec, &m).ok());
      EXPECT_TRUE(m.success) << e.episode_id << " dtg " << m.dtg;
      all.push_back(m);
    }
  }
  ASSERT_GE(all.size(), 15u);
  AggregateMetrics agg;
  ASSERT_TRUE(Aggregate(all, &agg).ok());
  std::printf("oracle: %d episodes, SR %.1f, SPL %.1f\n", agg.episodes, agg.success_rate, agg.spl);
  EXPECT_GE(agg.success_rate, 100.0);
  // 0.25 m steps on 30 deg headings cannot follow the 8-connected geodesic exactly, but the
  // planned paths come close (96.6 % measured).
  EXPECT_GE(agg.spl, 90.0);
  EXPECT_LE(agg.spl, 100.0);
}

TEST(EpisodeRunner, StandingStillFailsAndScoresZero) {
  const Fixture f = Make(100020, 2);
  ASSERT_FALSE(f.episodes.empty());
  const Episode& e = f.episodes[0];
  RecordedEpisode rec;
  ASSERT_TRUE(RunDiscreteEpisode(
                  f.grid, e, [](const AgentState&, int32_t, bool) { return Action::kStop; }, &rec)
                  .ok());
  ASSERT_EQ(rec.steps.size(), 2u);
  EpisodeMetrics m;
  ASSERT_TRUE(ScoreEpisode(f.grid, e, rec, &m).ok());
  EXPECT_FALSE(m.success);
  EXPECT_EQ(m.spl, 0.0);
  EXPECT_NEAR(m.dtg, e.geodesic_distance, 1e-9);
  EXPECT_EQ(m.soft_spl, 0.0);
}

TEST(EpisodeRunner, ContinuousModeAndReferenceReplayRoundTrip) {
  const Fixture f = Make(100021, 2);
  ASSERT_FALSE(f.episodes.empty());
  RecordedEpisode rec;
  ASSERT_TRUE(RunContinuousEpisode(
                  f.grid, f.episodes[0], QuadrupedGo2Profile(), 0.2, 25,
                  [](const AgentState&, int32_t, bool collided) {
                    return collided ? Eigen::Vector3d(0, 0, 1.0) : Eigen::Vector3d(0.5, 0, 0.2);
                  },
                  &rec)
                  .ok());
  ASSERT_EQ(rec.steps.size(), 27u);                   // start + 25 periods + STOP
  rec.steps[3].intent = Eigen::Vector2d(1.25, -2.5);  // an intent on one step only
  EXPECT_EQ(rec.steps[1].action, Action::kOther);
  EXPECT_GT((rec.steps.back().state.position - rec.steps.front().state.position).norm(), 0.2);
  const std::string path = "/tmp/intentnav_replay_test.json";
  ASSERT_TRUE(SaveReferenceReplay(path, {rec}).ok());
  std::vector<RecordedEpisode> loaded;
  ASSERT_TRUE(LoadReferenceReplay(path, &loaded).ok());
  ASSERT_EQ(loaded.size(), 1u);
  ASSERT_EQ(loaded[0].steps.size(), rec.steps.size());
  for (std::size_t i = 0; i < rec.steps.size(); ++i) {
    EXPECT_EQ(loaded[0].steps[i].action, rec.steps[i].action);
    EXPECT_NEAR(loaded[0].steps[i].state.position.x(), rec.steps[i].state.position.x(), 1e-12);
    EXPECT_NEAR(loaded[0].steps[i].state.yaw, rec.steps[i].state.yaw, 1e-9);
    EXPECT_EQ(loaded[0].steps[i].intent.has_value(), i == 3) << i;
  }
  EXPECT_EQ(*loaded[0].steps[3].intent, Eigen::Vector2d(1.25, -2.5));
  // A malformed intent is an invalid file, and the output is left as it was.
  for (const char* bad : {R"("intent": [1.0])", R"("intent": "here")", R"("intent": [1, "y"])"}) {
    std::ofstream(path) << R"({"frame": "intentnav_z_up", "episodes": [{"episode_id": "e", )"
                        << R"("scene_id": "s", "object_category": "chair", "reference_replay": [)"
                        << R"({"action": "STOP", "agent_state": {"position": [0, 0, 0], )"
                        << R"("rotation": [1, 0, 0, 0]}, )" << bad << "}]}]}";
    EXPECT_EQ(LoadReferenceReplay(path, &loaded).code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_EQ(loaded.size(), 1u);
  }
  std::remove(path.c_str());
  EXPECT_EQ(LoadReferenceReplay("/nonexistent.json", &loaded).code(), StatusCode::kIo);
}

}  // namespace
}  // namespace intentnav::sim
