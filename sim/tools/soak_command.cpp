// intentnav-sim soak: one Navigator through episode after episode, memory sampled.
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "intentnav/sim/benchmark/benchmark.h"
#include "intentnav/sim/benchmark/soak.h"

namespace intentnav::sim::tools {

int SoakCommand(const SoakRequest& r) {
  BenchmarkRequest req;
  req.split = r.split;
  req.houses = r.houses;
  req.episodes_per_house = r.per_house;
  req.selector = r.selector;
  req.config = r.config;
  req.seed = r.seed;
  BenchmarkOptions bench;
  std::vector<Episode> episodes;
  if (const Status s = PrepareBenchmark(req, &bench, &episodes); !s.ok()) return Fail(s);
  SoakOptions options;
  options.navigator = bench.navigator;
  options.closed_loop = bench.closed_loop;
  options.steps = r.steps;
  options.sample_every = r.sample_every;
  std::fprintf(stderr, "soak: %lld actions over %zu episodes (%s split, cycled), selector %s\n",
               static_cast<long long>(r.steps), episodes.size(), r.split.c_str(),
               r.selector.c_str());
  const bool tty = isatty(fileno(stderr)) != 0;
  int last_bucket = -1;
  const auto progress = [&](const SoakSample& s) {
    const int bucket = static_cast<int>(20 * s.step / std::max<int64_t>(1, r.steps));
    if (!tty && bucket == last_bucket) return;
    last_bucket = bucket;
    std::fprintf(
        stderr,
        tty ? "\r  %6lld / %lld actions  episode %d  RSS %.1f MiB  navigator %.1f MiB  %.0f s\033[K"
            : "  %6lld / %lld actions  episode %d  RSS %.1f MiB  navigator %.1f MiB  %.0f s\n",
        static_cast<long long>(s.step), static_cast<long long>(r.steps), s.episode, s.rss_mb,
        s.navigator_mb, s.wall_seconds);
    std::fflush(stderr);
  };
  SoakResult result;
  if (const Status s = RunSoak(episodes, options, &result, progress); !s.ok()) return Fail(s);
  if (tty) std::fprintf(stderr, "\n");
  std::printf(
      "soak: %lld actions, %d episodes (%d successes, %d navigator errors) in %.0f s\n"
      "RSS: start %.1f MiB, max %.1f MiB in the first half, %.1f MiB in the second half "
      "(growth %+.1f MiB); navigator memory max %.2f MiB\n",
      static_cast<long long>(result.steps), result.episodes, result.successes,
      result.navigator_errors, result.wall_seconds, result.samples.front().rss_mb,
      result.rss_first_half_max_mb, result.rss_second_half_max_mb, result.rss_growth_mb,
      result.navigator_max_mb);
  if (!r.out_dir.empty()) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(r.out_dir, ec);
    const std::string csv = (fs::path(r.out_dir) / "soak.csv").string();
    const std::string png = (fs::path(r.out_dir) / "soak.png").string();
    if (const Status s = WriteSoakCsv(result, csv); !s.ok()) return Fail(s);
    if (const Status s = WriteSoakPlot(result, png); !s.ok()) return Fail(s);
    std::printf("wrote %s and %s\n", csv.c_str(), png.c_str());
  }
  if (r.max_growth_mb > 0.0 && result.rss_growth_mb > r.max_growth_mb) {
    std::fprintf(stderr,
                 "error: RSS grew %.1f MiB from the first to the second half (limit %.1f)\n",
                 result.rss_growth_mb, r.max_growth_mb);
    return 1;
  }
  return 0;
}

}  // namespace intentnav::sim::tools
