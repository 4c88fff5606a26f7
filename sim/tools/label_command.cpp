// intentnav-sim label: Frontier-based Human-Intent Labeling of demonstrations into a training
// corpus shard (sim/intent_labeling.h, sim/training_corpus.h).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include <opencv2/core/utility.hpp>

#include "commands.h"
#include "intentnav/config/yaml_config.h"
#include "intentnav/sim/training/intent_labeling.h"
#include "intentnav/sim/training/training_corpus.h"

namespace intentnav::sim::tools {
namespace {

Status ParseShard(const std::string& text, int32_t* index, int32_t* count) {
  const std::size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument(text);
    std::size_t a = 0, b = 0;
    *index = std::stoi(text.substr(0, slash), &a);
    *count = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    return Status(StatusCode::kInvalidArgument, "--shard must look like i/N, got '" + text + "'");
  }
  if (*count < 1 || *index < 0 || *index >= *count)
    return Status(StatusCode::kInvalidArgument, "--shard i/N needs 0 <= i < N");
  return Status::Ok();
}

void PrintStats(const CorpusStats& s) {
  const double frontier_steps =
      static_cast<double>(std::max<int64_t>(1, s.samples - s.target_samples));
  std::printf("corpus shard statistics (cf. paper table 12)\n");
  std::printf("  demonstrations loaded          %d\n", s.episodes);
  std::printf("  kept after filtering           %d\n", s.kept);
  for (const auto& [why, n] : s.dropped) std::printf("    dropped (%s)  %d\n", why.c_str(), n);
  std::printf("  candidate-level samples        %lld (%lld target steps)\n",
              static_cast<long long>(s.samples), static_cast<long long>(s.target_samples));
  std::printf("  average candidates per step    %.1f\n",
              s.samples ? static_cast<double>(s.candidates) / static_cast<double>(s.samples) : 0.0);
  std::printf("  maximum candidates per step    %d\n", s.max_candidates);
  std::printf("  memory frames                  %lld\n", static_cast<long long>(s.images));
  std::printf("  strategy 2 fell back to 1      %.1f %% of frontier steps\n",
              100.0 * static_cast<double>(s.fallbacks) / frontier_steps);
  std::printf("  label agreement 0=1 / 0=2 / 1=2  %.1f / %.1f / %.1f %%\n",
              100.0 * static_cast<double>(s.agree_01) / frontier_steps,
              100.0 * static_cast<double>(s.agree_02) / frontier_steps,
              100.0 * static_cast<double>(s.agree_12) / frontier_steps);
  if (s.intent_steps > 0) {
    const double n = static_cast<double>(s.intent_steps);
    std::printf(
        "  recorded intent recovered by strategy 0 / 1 / 2  %.1f / %.1f / %.1f %% of %lld "
        "frontier steps\n",
        100.0 * static_cast<double>(s.intent_agree_0) / n,
        100.0 * static_cast<double>(s.intent_agree_1) / n,
        100.0 * static_cast<double>(s.intent_agree_2) / n, static_cast<long long>(s.intent_steps));
  }
  std::printf("  goal categories                %zu\n", s.samples_per_goal.size());
}

}  // namespace

int LabelCommand(const LabelRequest& r) {
  int32_t index = 0, count = 1;
  if (const Status s = ParseShard(r.shard, &index, &count); !s.ok()) return Fail(s);
  if (r.jobs < 1 || r.jobs > 256)
    return Fail(Status(StatusCode::kInvalidArgument, "jobs must be in [1, 256]"));
  std::vector<Episode> episodes;
  std::vector<RecordedEpisode> demos;
  if (const Status s = LoadEpisodes(r.episodes, &episodes); !s.ok()) return Fail(s);
  if (const Status s = LoadReferenceReplay(r.demos, &demos); !s.ok()) return Fail(s);
  std::map<std::string, const Episode*> by_id;
  for (const Episode& e : episodes) by_id[e.episode_id] = &e;
  std::vector<std::pair<const RecordedEpisode*, const Episode*>> work;
  for (std::size_t i = 0; i < demos.size(); ++i) {
    if (static_cast<int32_t>(i % static_cast<std::size_t>(count)) != index) continue;
    const auto it = by_id.find(demos[i].episode_id);
    if (it == by_id.end())
      return Fail(Status(StatusCode::kInvalidArgument, "demonstration " + demos[i].episode_id +
                                                           " has no episode in " + r.episodes));
    work.emplace_back(&demos[i], it->second);
    if (r.limit > 0 && static_cast<int32_t>(work.size()) >= r.limit) break;
  }
  runtime::NavigatorOptions nav;
  if (!r.config.empty()) {
    if (const Status s = config::LoadNavigatorOptionsFile(r.config, &nav); !s.ok()) return Fail(s);
  }
  nav.selection.selector = "nearest";
  ClosedLoopOptions loop;
  IntentLabelingOptions lo;
  lo.every = r.every;
  if (const Status s = ValidateIntentLabelingOptions(lo); !s.ok()) return Fail(s);

  char name[64];
  std::snprintf(name, sizeof(name), "shard-%05d-of-%05d", index, count);
  const std::string dir = (std::filesystem::path(r.out_dir) / name).string();
  CorpusWriter writer;
  CorpusWriterOptions wo;
  wo.chat = r.chat;
  if (const Status s = writer.Open(dir, wo); !s.ok()) return Fail(s);
  const int32_t jobs =
      std::min<int32_t>(r.jobs, std::max<int32_t>(1, static_cast<int32_t>(work.size())));
  if (jobs > 1) cv::setNumThreads(1);
  std::fprintf(stderr, "label: %zu demonstrations in shard %d/%d, %d job%s, every %d steps\n",
               work.size(), index, count, jobs, jobs == 1 ? "" : "s", r.every);
  const auto t0 = std::chrono::steady_clock::now();
  // Chunks of a few episodes per worker, written in input order: the shard's content does not
  // depend on the number of jobs, and memory stays bounded (samples carry 448^2 renders).
  const std::size_t chunk = static_cast<std::size_t>(jobs) * 2;
  std::vector<std::unique_ptr<HouseWorld>> worlds(static_cast<std::size_t>(jobs));
  for (std::size_t begin = 0; begin < work.size(); begin += chunk) {
    const std::size_t end = std::min(work.size(), begin + chunk);
    std::vector<LabeledEpisode> results(end - begin);
    std::vector<Status> errors(end - begin);
    std::atomic<std::size_t> next{begin};
    const auto worker = [&](int32_t j) {
      for (;;) {
        const std::size_t i = next.fetch_add(1);
        if (i >= end) return;
        const Episode& e = *work[i].second;
        std::unique_ptr<HouseWorld>& world = worlds[static_cast<std::size_t>(j)];
        if (!world || world->seed() != e.house_seed) {
          world.reset();
          if (Status s = HouseWorld::Create(e.house_seed, AgentBody{}, &world); !s.ok()) {
            errors[i - begin] = std::move(s);
            continue;
          }
        }
        errors[i - begin] =
            LabelDemonstration(*work[i].first, e, world.get(), nav, loop, lo, &results[i - begin]);
      }
    };
    std::vector<std::thread> threads;
    for (int32_t j = 1; j < jobs; ++j) threads.emplace_back(worker, j);
    worker(0);
    for (std::thread& t : threads) t.join();
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (!errors[i].ok())
        return Fail(Status(errors[i].code(),
                           work[begin + i].first->episode_id + ": " + errors[i].message()));
      if (const Status s = writer.Add(results[i]); !s.ok()) return Fail(s);
    }
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "label: %zu/%zu demonstrations, %lld samples, %.1f s\n", end, work.size(),
                 static_cast<long long>(writer.stats().samples), sec);
  }
  if (const Status s = writer.Close(); !s.ok()) return Fail(s);
  PrintStats(writer.stats());
  std::printf("wrote %s\n", dir.c_str());
  return 0;
}

}  // namespace intentnav::sim::tools
