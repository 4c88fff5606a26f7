// intentnav-sim demos: human-like demonstrations in the Habitat-Web reference_replay format.
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include <opencv2/core/utility.hpp>

#include "commands.h"
#include "intentnav/sim/benchmark/benchmark.h"
#include "intentnav/sim/benchmark/benchmark_report.h"
#include "intentnav/sim/episodes/episode_runner.h"
#include "intentnav/sim/training/demonstrator.h"

namespace intentnav::sim::tools {

int DemosCommand(const DemosRequest& r) {
  BenchmarkRequest req;
  req.episodes_file = r.episodes;
  req.split = r.split;
  req.houses = r.houses;
  req.episodes_per_house = r.per_house;
  req.limit = r.limit;
  req.jobs = r.jobs;
  req.seed = r.seed;
  req.config = r.config;
  req.out_dir = r.out_dir;
  req.video_episodes = r.video_episodes;
  BenchmarkOptions options;
  std::vector<Episode> episodes;
  if (const Status s = PrepareBenchmark(req, &options, &episodes); !s.ok()) return Fail(s);
  if (options.jobs > 1) cv::setNumThreads(1);
  options.navigator = DemonstratorNavigatorOptions(options.navigator);
  options.keep_recordings = true;
  options.policy_name = "demonstrator";
  const DemonstratorOptions demo = r.demonstrator;
  if (const Status s = ValidateDemonstratorOptions(demo); !s.ok()) return Fail(s);
  const uint32_t seed = r.seed;
  options.hooks = [demo, seed](const Episode& e, HouseWorld* world, EpisodeHooks* hooks) {
    return MakeDemonstrator(&world->house(), e, demo, EpisodeSeed(seed ^ 0xde30u, e.episode_id),
                            hooks);
  };
  std::fprintf(stderr, "demos: %zu episodes (%s split), %d job%s\n", episodes.size(),
               r.split.c_str(), options.jobs, options.jobs == 1 ? "" : "s");
  const bool tty = isatty(fileno(stderr)) != 0;
  int last_bucket = -1;
  const auto progress = [&](const BenchmarkProgress& p) {
    const std::string line = FormatProgressLine(p);
    const int bucket = p.total > 0 ? 20 * p.done / p.total : 20;
    if (!tty && bucket == last_bucket && p.done != p.total) return;
    last_bucket = bucket;
    std::fprintf(stderr, tty ? "\r%s\033[K%s" : "%s%s\n", line.c_str(),
                 tty && p.done == p.total ? "\n" : "");
    std::fflush(stderr);
  };
  BenchmarkResult result;
  if (const Status s = RunBenchmark(episodes, options, &result, progress); !s.ok()) return Fail(s);
  std::printf("%s", FormatResultsTable(result).c_str());
  std::printf(
      "reference: Habitat-Web human demonstrations 92.7 SR / 42.5 SPL (paper), "
      "MP3D demos ~88.9 SR / ~39.9 SPL\n");
  std::vector<RecordedEpisode> recorded;
  for (BenchmarkEpisode& e : result.episodes) recorded.push_back(std::move(e.recorded));
  namespace fs = std::filesystem;
  const std::string eps = (fs::path(r.out_dir) / "episodes.json").string();
  const std::string replay = (fs::path(r.out_dir) / "reference_replay.json").string();
  const std::string json = (fs::path(r.out_dir) / "results.json").string();
  if (const Status s = SaveEpisodes(eps, episodes); !s.ok()) return Fail(s);
  if (const Status s = SaveReferenceReplay(replay, recorded); !s.ok()) return Fail(s);
  if (const Status s = WriteBenchmarkJson(result, &req, json); !s.ok()) return Fail(s);
  std::printf("wrote %s, %s (%zu demonstrations), %s\n", eps.c_str(), replay.c_str(),
              recorded.size(), json.c_str());
  return 0;
}

}  // namespace intentnav::sim::tools
