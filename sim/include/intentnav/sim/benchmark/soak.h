// Soak: one Navigator (what firmware keeps for its lifetime) driven closed-loop through
// episode after episode for a fixed number of actions, with the process's resident memory and
// the navigator's own memory sampled along the way. Memory must plateau: map tiles, visual
// memories, pose history, trajectory and latency reservoirs are all bounded, and Reset()
// between episodes must give everything back.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "intentnav/runtime/navigator_options.h"
#include "intentnav/sim/closed_loop/closed_loop.h"
#include "intentnav/sim/episodes/episode.h"

namespace intentnav::sim {

struct SoakOptions {
  runtime::NavigatorOptions navigator;
  ClosedLoopOptions closed_loop;
  int64_t steps = 100000;      // actions in all (the episode that crosses it is finished)
  int32_t sample_every = 500;  // actions between memory samples
};

struct SoakSample {
  int64_t step = 0;           // actions so far
  int32_t episode = 0;        // episodes started so far (1 during the first)
  double rss_mb = 0.0;        // process resident set (MiB)
  double navigator_mb = 0.0;  // Navigator::memory_bytes() (MiB)
  double wall_seconds = 0.0;
};

struct SoakResult {
  std::vector<SoakSample> samples;  // the first at step 0, before any episode
  int64_t steps = 0;
  int32_t episodes = 0;
  int32_t successes = 0;
  int32_t navigator_errors = 0;  // episodes that ended on a navigator error
  double wall_seconds = 0.0;
  // Plateau figures over the samples: the largest RSS of the first and of the second half
  // of the run (by step) and their difference, the growth that a leak would show.
  double rss_first_half_max_mb = 0.0;
  double rss_second_half_max_mb = 0.0;
  double rss_growth_mb = 0.0;
  double navigator_max_mb = 0.0;
};

// The resident set of this process (MiB) from /proc/self/statm; 0 where unavailable.
double ResidentMemoryMiB();

// Cycles through `episodes` (in order, wrapping) until options.steps actions have run.
// kInvalidArgument on no episodes or bad counts; navigator creation errors are returned;
// an episode's navigator error is counted and the soak goes on.
Status RunSoak(const std::vector<Episode>& episodes, const SoakOptions& options, SoakResult* result,
               const std::function<void(const SoakSample&)>& on_sample = {});

// soak.csv (one row per sample) and soak.png (RSS and navigator memory against actions).
Status WriteSoakCsv(const SoakResult& result, const std::string& path);
Status WriteSoakPlot(const SoakResult& result, const std::string& path);

}  // namespace intentnav::sim
