// intentnav-sim bench: the closed-loop benchmark with progress, tables and results.json.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "commands.h"
#include "intentnav/sim/benchmark/benchmark.h"
#include "intentnav/sim/benchmark/benchmark_report.h"

namespace intentnav::sim::tools {

int BenchCommand(BenchmarkRequest req) {
  BenchmarkOptions options;
  std::vector<Episode> episodes;
  if (const Status s = PrepareBenchmark(req, &options, &episodes); !s.ok()) return Fail(s);
  if (options.jobs > 1) cv::setNumThreads(1);  // the workers already use the cores
  std::fprintf(stderr, "bench: %zu episodes, selector %s, config %s, %d job%s, step %.2f s%s",
               episodes.size(), req.selector.c_str(),
               req.config.empty() ? "(built-in defaults)" : req.config.c_str(), options.jobs,
               options.jobs == 1 ? "" : "s", req.step_seconds,
               req.sensor_noise ? ", sensor noise on" : "");
  std::fprintf(stderr, "\n");
  const bool tty = isatty(fileno(stderr)) != 0;
  int last_bucket = -1;
  const auto progress = [&](const BenchmarkProgress& p) {
    const std::string line = FormatProgressLine(p);
    if (tty) {
      std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), p.done == p.total ? "\n" : "");
    } else {
      const int bucket = p.total > 0 ? 20 * p.done / p.total : 20;
      if (bucket == last_bucket && p.done != p.total) return;
      last_bucket = bucket;
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  };
  BenchmarkResult result;
  if (const Status s = RunBenchmark(episodes, options, &result, progress); !s.ok()) {
    if (tty) std::fprintf(stderr, "\n");
    return Fail(s);
  }
  std::printf("%s\n%s\n%s", FormatResultsTable(result).c_str(),
              FormatFailureTable(result.ends).c_str(), FormatLatencyTable(result).c_str());
  if (!options.out_dir.empty()) {
    const std::string json = (std::filesystem::path(options.out_dir) / "results.json").string();
    if (const Status s = WriteBenchmarkJson(result, &req, json); !s.ok()) return Fail(s);
    int maps = 0, videos = 0;
    for (const BenchmarkEpisode& e : result.episodes) {
      maps += e.map_png.empty() ? 0 : 1;
      videos += e.video.empty() ? 0 : 1;
    }
    std::printf("wrote %s, %d final-map PNGs, %d video%s to %s\n", json.c_str(), maps, videos,
                videos == 1 ? "" : "s", options.out_dir.c_str());
  }
  return 0;
}

}  // namespace intentnav::sim::tools
