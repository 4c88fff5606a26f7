// The soak harness: samples on a fixed action period across episodes of one Navigator, the
// plateau figures computed from them, the CSV and plot files, and bad requests refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "intentnav/config/yaml_config.h"
#include "intentnav/sim/benchmark/soak.h"
#include "intentnav/sim/episodes/episode_runner.h"
#include "intentnav/sim/world/house.h"

namespace intentnav::sim {
namespace {

SoakOptions Options(int64_t steps, int32_t every) {
  SoakOptions o;
  EXPECT_TRUE(config::LoadNavigatorOptionsFile(
                  std::string(INTENTNAV_CONFIG_DIR) + "/habitat_sim.yaml", &o.navigator)
                  .ok());
  o.navigator.selection.selector = "nearest";
  o.steps = steps;
  o.sample_every = every;
  return o;
}

std::vector<Episode> TwoEpisodes() {
  std::vector<Episode> eps;
  EXPECT_TRUE(GenerateEpisodes(GenerateHouse(100003), 2, 0, EpisodeOptions{}, &eps).ok());
  return eps;
}

TEST(Soak, SamplesEveryPeriodAcrossEpisodesOfOneNavigator) {
  const std::vector<Episode> eps = TwoEpisodes();
  ASSERT_EQ(eps.size(), 2u);
  // More actions than one episode takes at most (500), so the soak must wrap around.
  const SoakOptions o = Options(600, 50);
  SoakResult r;
  int callbacks = 0;
  ASSERT_TRUE(RunSoak(eps, o, &r, [&](const SoakSample&) { ++callbacks; }).ok());
  EXPECT_GE(r.steps, 600);
  EXPECT_GE(r.episodes, 2);
  ASSERT_GE(r.samples.size(), 13u);  // step 0, then every 50 actions up to >= 600
  EXPECT_EQ(callbacks, static_cast<int>(r.samples.size()));
  EXPECT_EQ(r.samples.front().step, 0);
  EXPECT_EQ(r.samples.back().step, r.steps);
  for (std::size_t i = 1; i + 1 < r.samples.size(); ++i) {
    EXPECT_EQ(r.samples[i].step, static_cast<int64_t>(50 * i));
  }
  double first = 0, second = 0;
  for (const SoakSample& s : r.samples) {
    EXPECT_GT(s.rss_mb, 0.0);
    double& half = 2 * s.step <= r.steps ? first : second;
    half = std::max(half, s.rss_mb);
  }
  EXPECT_DOUBLE_EQ(r.rss_first_half_max_mb, first);
  EXPECT_DOUBLE_EQ(r.rss_second_half_max_mb, second);
  EXPECT_DOUBLE_EQ(r.rss_growth_mb, second - first);
  EXPECT_GT(r.navigator_max_mb, 0.0);  // the map holds tiles while an episode runs

  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "intentnav_soak_test";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(WriteSoakCsv(r, (dir / "soak.csv").string()).ok());
  ASSERT_TRUE(WriteSoakPlot(r, (dir / "soak.png").string()).ok());
  std::ifstream csv(dir / "soak.csv");
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, static_cast<int>(r.samples.size()) + 1);  // with the header
  EXPECT_GT(std::filesystem::file_size(dir / "soak.png"), 1000u);
  std::filesystem::remove_all(dir);
}

TEST(Soak, BadRequestsAreErrors) {
  const std::vector<Episode> eps = TwoEpisodes();
  SoakResult r;
  EXPECT_EQ(RunSoak({}, Options(10, 5), &r).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(RunSoak(eps, Options(0, 5), &r).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(RunSoak(eps, Options(10, 0), &r).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(RunSoak(eps, Options(10, 5), nullptr).code(), StatusCode::kNullArgument);
  SoakOptions bad = Options(10, 5);
  bad.closed_loop.step_seconds = -1.0;
  EXPECT_NE(RunSoak(eps, bad, &r).code(), StatusCode::kOk);
  EXPECT_TRUE(r.samples.empty());  // untouched on error
  EXPECT_EQ(WriteSoakPlot(SoakResult{}, "/tmp/x.png").code(), StatusCode::kInvalidArgument);
  SoakResult one;
  one.samples.push_back(SoakSample{});
  EXPECT_EQ(WriteSoakCsv(one, "/nonexistent-dir/soak.csv").code(), StatusCode::kIo);
}

}  // namespace
}  // namespace intentnav::sim
