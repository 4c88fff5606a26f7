// The closed-loop ObjectNav benchmark: many episodes through RunClosedLoopEpisode on J
// worker threads (each with its house world and, per episode, a fresh Navigator, so results
// do not depend on scheduling; results ordered by episode), aggregated with the SDK's
// metrics, with the navigator's per-module latency pooled over all episodes and the
// simulator's own render time. Optional outputs (final map
// PNG per episode, side-by-side RGB | BEV video of the first episodes) go to an output folder.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "intentnav/runtime/latency_stats.h"
#include "intentnav/runtime/navigator_options.h"
#include "intentnav/sim/closed_loop/closed_loop.h"
#include "intentnav/sim/closed_loop/episode_outcome.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/episodes/episode_metrics.h"

namespace intentnav::sim {

// What the CLI asks for, before anything is loaded (all of it checked by PrepareBenchmark).
struct BenchmarkRequest {
  std::string episodes_file;  // episode JSON; empty: generate from split / houses / per-house
  std::string split = "val";  // train | val | test
  int32_t houses = 4;         // first N houses of the split
  int32_t episodes_per_house = 5;
  std::string selector = "nearest";         // random | nearest | heading | learned | vlm | a module
  std::string model;                        // learned selector's model folder (empty: the default)
  std::string endpoint;                     // a module's `endpoint` (the VLM server's base URL)
  std::vector<std::string> module_options;  // KEY=VALUE of the module's section
  std::string config;                       // navigator YAML; empty: built-in (paper) defaults
  int32_t limit = 0;                        // first N episodes (0: all)
  uint32_t seed = 0;                        // selector seed and detector / noise seeds
  int32_t jobs = 1;                         // worker threads
  double step_seconds = 0.25;               // sim time per action
  bool sensor_noise = false;                // depth noise, dropout and pose noise (sensor_noise.h)
  std::string out_dir;                      // empty: write nothing
  int32_t video_episodes = 1;               // first K episodes get a video (when out_dir is set)
};

// Per-episode customisation of the closed loop: a selector to plug into the episode's
// navigator (replacing the configured one) and an action filter. Called on the worker thread
// that runs the episode; used by the demonstrator.
struct EpisodeHooks {
  std::unique_ptr<policy::Selector> selector;  // empty: the navigator's configured selector
  ClosedLoopActionFilter action_filter;
};
using EpisodeHooksFactory =
    std::function<Status(const Episode& episode, HouseWorld* world, EpisodeHooks* hooks)>;

struct BenchmarkOptions {
  runtime::NavigatorOptions navigator;  // selection.selector is the benchmarked selector
  ClosedLoopOptions closed_loop;
  int32_t jobs = 1;
  std::string out_dir;  // empty: no files
  int32_t video_episodes = 1;
  bool write_maps = true;  // final-map PNG per episode (when out_dir is set)
  double video_fps = 8.0;
  EpisodeHooksFactory hooks;     // empty: every episode runs the configured navigator as is
  bool keep_recordings = false;  // fill BenchmarkEpisode::recorded (the reference_replay steps)
  std::string policy_name;       // shown in videos and results; empty: the selector's name
};

struct BenchmarkEpisode {
  std::string episode_id;
  std::string scene_id;
  uint32_t house_seed = 0;
  std::string object_category;
  double geodesic_distance = 0.0;  // m, from the episode
  EpisodeMetrics metrics;
  int32_t actions = 0;
  int32_t decisions = 0;
  int32_t collisions = 0;
  int32_t forced_decisions = 0;
  // Waits for a decision that ran past ClosedLoopOptions::decision_timeout of wall time. The
  // run then went on with the previous waypoint, so its result depends on machine load.
  int32_t decision_timeouts = 0;
  runtime::NavState final_state = runtime::NavState::kIdle;
  bool target_accepted = false;
  double wall_seconds = 0.0;
  double render_ms_mean = 0.0;  // sim render time per frame
  std::string map_png;          // written files (empty when none)
  std::string video;
  std::string error;         // the navigator error that ended the episode early (empty: none)
  EpisodeOutcome outcome;    // how it ended (the failure taxonomy)
  RecordedEpisode recorded;  // only with BenchmarkOptions::keep_recordings
};

struct BenchmarkResult {
  std::string selector;
  std::vector<BenchmarkEpisode> episodes;  // in input order
  AggregateMetrics aggregate;
  double mean_actions = 0.0;
  double blocked_rate = 0.0;  // blocked forward moves / actions, over all episodes
  // Navigator::Latency() pooled over the episodes' navigators (count, mean, std and max
  // exact; the median is the count-weighted mean of the episodes' medians).
  runtime::LatencyReport latency;
  runtime::LatencySummary sim_render;  // per frame, exact
  double wall_seconds = 0.0;
  int32_t jobs = 1;
  int32_t errored_episodes = 0;   // ended early by a navigator error (counted as failures)
  int32_t decision_timeouts = 0;  // sum over the episodes (0: the run did not depend on load)
  FailureTable ends;              // how the episodes ended, overall and per goal category
};

struct BenchmarkProgress {
  int32_t done = 0, total = 0;
  int32_t successes = 0;
  double elapsed_seconds = 0.0;
};
// Called under the benchmark's lock after each finished episode (any worker thread).
using BenchmarkProgressCallback = std::function<void(const BenchmarkProgress&)>;

// Resolves a request: loads or generates the episodes (limit applied), loads the config,
// checks the selector name, jobs, step and output folder (created if needed). Errors name
// the bad input; nothing is run.
Status PrepareBenchmark(const BenchmarkRequest& request, BenchmarkOptions* options,
                        std::vector<Episode>* episodes);

// Episodes of the first `houses` houses of a split (GenerateEpisodes with episode seed 0,
// like `intentnav-sim episodes`).
Status GenerateSplitEpisodes(const std::string& split, int32_t houses, int32_t per_house,
                             std::vector<Episode>* out);

Status RunBenchmark(const std::vector<Episode>& episodes, const BenchmarkOptions& options,
                    BenchmarkResult* out, const BenchmarkProgressCallback& progress = {});

// Pools latency summaries of disjoint sample sets (see BenchmarkResult::latency).
runtime::LatencySummary PoolLatency(const std::vector<runtime::LatencySummary>& parts);
// Summary of raw samples (ms): count, mean, sample std, exact median, max.
runtime::LatencySummary SummariseSamples(std::vector<double> samples);

}  // namespace intentnav::sim
