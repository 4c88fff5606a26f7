// The subcommands of intentnav-sim, one *_command.cpp each, and what they share
// (command_support.cpp); intentnav_sim_main.cpp parses the command line.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/sim/benchmark/benchmark.h"
#include "intentnav/sim/episodes/episode_metrics.h"
#include "intentnav/sim/training/demonstrator.h"

namespace intentnav::sim::tools {

// Prints "error: CODE: message" to stderr and returns 1 (the exit status).
int Fail(const Status& s);

// configs/habitat_sim.yaml near the working directory or the binary; empty when none.
std::string FindDefaultConfig(const char* argv0);

// Prints "N episodes: SR .. SPL .. ..." for the episodes' aggregate (nothing when empty).
void PrintAggregate(const std::vector<EpisodeMetrics>& metrics);

// Summary and top-down PNG of the house of a seed (mpp: metres per pixel).
int HouseCommand(uint32_t seed, const std::string& out, double mpp);

// RGB, depth, instance and detection PNGs at out-prefix; x, y, yaw NaN: a default viewpoint.
int RenderCommand(uint32_t seed, const std::string& prefix, double x, double y, double yaw,
                  bool noise);

// Episodes of the first `houses` houses of a split (0: all) as episode JSON.
int EpisodesCommand(const std::string& split, int houses, int per_house, const std::string& out);

// Steps the oracle or random policy (discrete or continuous mode) through the episodes, scores
// them and, when out is not empty, writes the trajectories as reference_replay JSON.
int RunCommand(const std::string& episodes_path, const std::string& policy, const std::string& mode,
               int limit, const std::string& out);

// Scores reference_replay trajectories against their episodes.
int ScoreCommand(const std::string& episodes_path, const std::string& replay_path);

// The closed-loop benchmark: progress on stderr, the tables on stdout, results.json in out_dir.
int BenchCommand(BenchmarkRequest request);

struct DemosRequest {
  std::string episodes;  // episode JSON; empty: generated from split / houses / per_house
  std::string split = "train";
  int32_t houses = 40;
  int32_t per_house = 5;
  int32_t limit = 0;
  int32_t jobs = 1;
  uint32_t seed = 0;
  std::string config;
  std::string out_dir = "demos";
  int32_t video_episodes = 1;
  DemonstratorOptions demonstrator;  // the person's habits (validated before the run)
};
// Runs the human-like demonstrator; writes episodes.json, reference_replay.json,
// results.json, final-map PNGs and a video to out_dir.
int DemosCommand(const DemosRequest& request);

struct LabelRequest {
  std::string episodes;  // episode JSON (the demonstrations' episodes)
  std::string demos;     // reference_replay JSON
  std::string out_dir = "corpus";
  std::string shard = "0/1";  // i/N: this process labels demonstrations i, i+N, i+2N, ...
  int32_t jobs = 1;
  int32_t every = 2;
  int32_t limit = 0;
  bool chat = false;  // also full-size images and InternVL chat JSONL
  std::string config;
};
int LabelCommand(const LabelRequest& request);

struct SoakRequest {
  std::string split = "val";
  int32_t houses = 8;
  int32_t per_house = 5;
  std::string selector = "nearest";
  std::string config;
  uint32_t seed = 0;
  int64_t steps = 100000;
  int32_t sample_every = 500;
  std::string out_dir = "soak-out";
  double max_growth_mb = 0.0;  // > 0: exit 1 when the RSS grows more from half to half
};
// Runs RunSoak; prints the plateau figures; writes soak.csv and soak.png to out_dir.
int SoakCommand(const SoakRequest& request);

}  // namespace intentnav::sim::tools
