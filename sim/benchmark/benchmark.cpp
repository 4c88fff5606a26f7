#include "intentnav/sim/benchmark/benchmark.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>

#include "intentnav/config/yaml_config.h"
#include "intentnav/policy/selector.h"
#include "intentnav/policy/selector_module.h"
#include "intentnav/runtime/navigator.h"
#include "intentnav/sim/benchmark/episode_media.h"
#include "intentnav/sim/benchmark/module_options.h"
#include "intentnav/sim/world/house.h"

namespace intentnav::sim {
namespace {

using Clock = std::chrono::steady_clock;

// A file-name-safe form of an episode id ("intentnav/house_100000/ep_3" ->
// "house_100000_ep_3").
std::string FileStem(std::size_t index, const std::string& id) {
  std::string s = id;
  const std::string prefix = "intentnav/";
  if (s.rfind(prefix, 0) == 0) s = s.substr(prefix.size());
  for (char& c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) c = '_';
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04zu_", index);
  return buf + s;
}

}  // namespace

Status GenerateSplitEpisodes(const std::string& split, int32_t houses, int32_t per_house,
                             std::vector<Episode>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "episodes output is NULL");
  uint32_t begin = 0, end = 0;
  INTENTNAV_RETURN_IF_ERROR(SplitSeeds(split, &begin, &end));
  if (houses < 0) return Status(StatusCode::kInvalidArgument, "houses must be >= 0");
  if (per_house < 1 || per_house > 1000)
    return Status(StatusCode::kInvalidArgument, "episodes per house must be in [1, 1000]");
  if (houses > 0) end = std::min<uint32_t>(end, begin + static_cast<uint32_t>(houses));
  std::vector<Episode> all;
  for (uint32_t seed = begin; seed < end; ++seed) {
    std::vector<Episode> eps;
    INTENTNAV_RETURN_IF_ERROR(
        GenerateEpisodes(GenerateHouse(seed), per_house, 0, EpisodeOptions{}, &eps));
    all.insert(all.end(), eps.begin(), eps.end());
  }
  *out = std::move(all);
  return Status::Ok();
}

Status PrepareBenchmark(const BenchmarkRequest& req, BenchmarkOptions* options,
                        std::vector<Episode>* episodes) {
  if (options == nullptr || episodes == nullptr)
    return Status(StatusCode::kNullArgument, "options or episodes output is NULL");
  if (req.jobs < 1 || req.jobs > 256)
    return Status(StatusCode::kInvalidArgument, "jobs must be in [1, 256]");
  if (req.limit < 0) return Status(StatusCode::kInvalidArgument, "limit must be >= 0");
  if (req.video_episodes < 0)
    return Status(StatusCode::kInvalidArgument, "video episodes must be >= 0");

  BenchmarkOptions o;
  if (!req.config.empty()) {
    INTENTNAV_RETURN_IF_ERROR(config::LoadNavigatorOptionsFile(req.config, &o.navigator));
  }
  o.navigator.selection.selector = req.selector;
  o.navigator.selection.model = req.model;
  o.navigator.selection.seed = req.seed;
  if (!req.endpoint.empty() || !req.module_options.empty()) {
    if (policy::IsBuiltinSelector(req.selector)) {
      return Status(StatusCode::kInvalidArgument,
                    "--endpoint and --module-option are for selector modules (vlm), not '" +
                        req.selector + "'");
    }
    INTENTNAV_RETURN_IF_ERROR(MergeModuleOptions(req.endpoint, req.module_options,
                                                 &o.navigator.selection.module_options));
  }
  {
    // Also loads a learned model (or reaches a VLM server) once, so a bad model folder or
    // module section fails before any episode.
    std::unique_ptr<policy::Selector> probe;
    if (const Status s = policy::MakeSelector(req.selector, req.seed, req.model,
                                              o.navigator.selection.module_options, &probe);
        !s.ok())
      return Status(s.code(), "selector '" + req.selector + "': " + s.message());
  }
  INTENTNAV_RETURN_IF_ERROR(config::ValidateNavigatorOptions(o.navigator));
  o.closed_loop.step_seconds = req.step_seconds;
  o.closed_loop.seed = req.seed;
  o.closed_loop.depth_noise.enabled = req.sensor_noise;
  o.closed_loop.pose_noise.enabled = req.sensor_noise;
  INTENTNAV_RETURN_IF_ERROR(ValidateClosedLoopOptions(o.closed_loop));
  o.jobs = req.jobs;
  o.video_episodes = req.video_episodes;

  std::vector<Episode> eps;
  if (!req.episodes_file.empty()) {
    INTENTNAV_RETURN_IF_ERROR(LoadEpisodes(req.episodes_file, &eps));
  } else {
    INTENTNAV_RETURN_IF_ERROR(
        GenerateSplitEpisodes(req.split, req.houses, req.episodes_per_house, &eps));
  }
  if (req.limit > 0 && static_cast<std::size_t>(req.limit) < eps.size()) eps.resize(req.limit);
  if (eps.empty()) return Status(StatusCode::kInvalidArgument, "no episodes to run");

  if (!req.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(req.out_dir, ec);
    if (ec || !std::filesystem::is_directory(req.out_dir))
      return Status(StatusCode::kIo, "cannot create output folder '" + req.out_dir + "'");
    o.out_dir = req.out_dir;
  }
  *options = std::move(o);
  *episodes = std::move(eps);
  return Status::Ok();
}

runtime::LatencySummary SummariseSamples(std::vector<double> v) {
  runtime::LatencySummary s;
  s.count = v.size();
  if (v.empty()) return s;
  double sum = 0.0, mx = v[0];
  for (double x : v) {
    sum += x;
    mx = std::max(mx, x);
  }
  s.mean_ms = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean_ms) * (x - s.mean_ms);
  s.std_ms = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  s.median_ms = v[mid];
  if (v.size() % 2 == 0)
    s.median_ms = 0.5 * (s.median_ms + *std::max_element(v.begin(), v.begin() + mid));
  s.max_ms = mx;
  return s;
}

runtime::LatencySummary PoolLatency(const std::vector<runtime::LatencySummary>& parts) {
  runtime::LatencySummary out;
  double sum = 0.0, median_weighted = 0.0;
  for (const runtime::LatencySummary& p : parts) {
    out.count += p.count;
    sum += p.mean_ms * static_cast<double>(p.count);
    median_weighted += p.median_ms * static_cast<double>(p.count);
    out.max_ms = std::max(out.max_ms, p.max_ms);
  }
  if (out.count == 0) return out;
  const double n = static_cast<double>(out.count);
  out.mean_ms = sum / n;
  out.median_ms = median_weighted / n;
  // Sums of squared deviations (sample std per part) recombined around the pooled mean.
  double m2 = 0.0;
  for (const runtime::LatencySummary& p : parts) {
    if (p.count == 0) continue;
    const double c = static_cast<double>(p.count);
    m2 +=
        p.std_ms * p.std_ms * (c - 1.0) + c * (p.mean_ms - out.mean_ms) * (p.mean_ms - out.mean_ms);
  }
  out.std_ms = out.count > 1 ? std::sqrt(m2 / (n - 1.0)) : 0.0;
  return out;
}

namespace {

// The name results and videos show for the selector.
std::string PolicyName(const BenchmarkOptions& options) {
  return options.policy_name.empty() ? options.navigator.selection.selector : options.policy_name;
}

// An episode's entry in the results, from its closed-loop run (the recording moved out when
// kept).
BenchmarkEpisode ToBenchmarkEpisode(const Episode& e, bool keep_recordings, ClosedLoopResult* r) {
  BenchmarkEpisode be;
  be.episode_id = e.episode_id;
  be.scene_id = e.scene_id;
  be.house_seed = e.house_seed;
  be.object_category = e.object_category;
  be.geodesic_distance = e.geodesic_distance;
  be.metrics = r->metrics;
  be.actions = r->actions;
  be.decisions = r->decisions;
  be.collisions = r->collisions;
  be.forced_decisions = r->forced_decisions;
  be.decision_timeouts = r->decision_timeouts;
  be.final_state = r->final_state;
  be.target_accepted = r->target_accepted;
  be.outcome = r->outcome;
  be.wall_seconds = r->wall_seconds;
  if (keep_recordings) be.recorded = std::move(r->recorded);
  if (!r->navigator_error.ok())
    be.error = std::string(StatusCodeName(r->navigator_error.code())) + ": " +
               r->navigator_error.message();
  double sum = 0.0;
  for (double x : r->render_ms) sum += x;
  be.render_ms_mean = r->render_ms.empty() ? 0.0 : sum / static_cast<double>(r->render_ms.size());
  return be;
}

// Runs episode `index` of the benchmark in `world` (its house) with a fresh Navigator: the
// video when it is among the first video_episodes, the final-map PNG, the entry in the results,
// the navigator's latency and the episode's render times (appended to *render_ms).
Status RunBenchmarkEpisode(std::size_t index, const Episode& e, const BenchmarkOptions& options,
                           HouseWorld* world, BenchmarkEpisode* out,
                           runtime::LatencyReport* latency, std::vector<double>* render_ms) {
  const std::string stem =
      options.out_dir.empty()
          ? std::string()
          : (std::filesystem::path(options.out_dir) / FileStem(index, e.episode_id)).string();
  EpisodeVideo video;
  ClosedLoopObserver observer;
  std::string video_path;
  if (!stem.empty() && static_cast<int32_t>(index) < options.video_episodes) {
    video_path = stem + ".avi";
    INTENTNAV_RETURN_IF_ERROR(video.Open(
        video_path, options.video_fps, options.closed_loop.camera.width,
        options.closed_loop.camera.height,
        e.episode_id + "  goal: " + e.object_category + "  (" + PolicyName(options) + ")"));
    observer = [&video](const ClosedLoopStepView& v) { (void)video.Add(v); };
  }
  std::unique_ptr<runtime::Navigator> navigator;
  INTENTNAV_RETURN_IF_ERROR(runtime::Navigator::Create(options.navigator, &navigator));
  runtime::Navigator* nav = navigator.get();
  ClosedLoopOptions closed_loop = options.closed_loop;
  if (options.hooks) {
    EpisodeHooks hooks;
    INTENTNAV_RETURN_IF_ERROR(options.hooks(e, world, &hooks));
    if (hooks.selector) INTENTNAV_RETURN_IF_ERROR(nav->SetSelector(std::move(hooks.selector)));
    if (hooks.action_filter) closed_loop.action_filter = std::move(hooks.action_filter);
  }
  ClosedLoopResult r;
  INTENTNAV_RETURN_IF_ERROR(RunClosedLoopEpisode(nav, world, e, closed_loop, &r, observer));
  std::string map_png;
  if (!video_path.empty()) INTENTNAV_RETURN_IF_ERROR(video.Close());
  if (!stem.empty() && options.write_maps) {
    map_png = stem + "_map.png";
    INTENTNAV_RETURN_IF_ERROR(WriteEpisodeMap(*nav, world->house(), e, r, map_png));
  }
  BenchmarkEpisode be = ToBenchmarkEpisode(e, options.keep_recordings, &r);
  be.video = video_path;
  be.map_png = map_png;
  render_ms->insert(render_ms->end(), r.render_ms.begin(), r.render_ms.end());
  *latency = nav->Latency();
  *out = std::move(be);
  return Status::Ok();
}

// The aggregate over the episodes (metrics, ends, means), the navigators' latency pooled and
// the sim's render times summarised.
Status SummariseBenchmark(const BenchmarkOptions& options, int32_t jobs,
                          std::vector<BenchmarkEpisode> results,
                          const std::vector<runtime::LatencyReport>& latency,
                          const std::vector<std::vector<double>>& render_ms, BenchmarkResult* out) {
  BenchmarkResult res;
  res.selector = PolicyName(options);
  res.jobs = jobs;
  std::vector<EpisodeMetrics> metrics;
  double actions = 0.0, blocked = 0.0;
  for (const BenchmarkEpisode& be : results) {
    metrics.push_back(be.metrics);
    actions += be.actions;
    blocked += be.collisions;
    res.errored_episodes += be.error.empty() ? 0 : 1;
    res.decision_timeouts += be.decision_timeouts;
    AddToFailureTable(be.object_category, be.outcome, &res.ends);
  }
  INTENTNAV_RETURN_IF_ERROR(Aggregate(metrics, &res.aggregate));
  res.mean_actions = actions / static_cast<double>(results.size());
  res.blocked_rate = actions > 0 ? blocked / actions : 0.0;
  for (int m = 0; m < static_cast<int>(runtime::LatencyModule::kCount); ++m) {
    std::vector<runtime::LatencySummary> parts;
    for (const runtime::LatencyReport& l : latency) parts.push_back(l.modules[m]);
    res.latency.modules[m] = PoolLatency(parts);
  }
  std::vector<double> all_render;
  for (const auto& v : render_ms) all_render.insert(all_render.end(), v.begin(), v.end());
  res.sim_render = SummariseSamples(std::move(all_render));
  res.episodes = std::move(results);
  *out = std::move(res);
  return Status::Ok();
}

}  // namespace

Status RunBenchmark(const std::vector<Episode>& episodes, const BenchmarkOptions& options,
                    BenchmarkResult* out, const BenchmarkProgressCallback& progress) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "result output is NULL");
  if (episodes.empty()) return Status(StatusCode::kInvalidArgument, "no episodes to run");
  if (options.jobs < 1) return Status(StatusCode::kInvalidArgument, "jobs must be >= 1");
  INTENTNAV_RETURN_IF_ERROR(ValidateClosedLoopOptions(options.closed_loop));
  const auto wall0 = Clock::now();
  const int32_t jobs = std::min<int32_t>(options.jobs, static_cast<int32_t>(episodes.size()));

  // A fresh Navigator per episode (each worker runs one at a time): an episode's run then
  // depends on nothing but the episode, whichever worker runs it after whatever episode.
  // Reusing one navigator per worker with Reset() is what a robot does, but any state that
  // Reset() misses would make results depend on the scheduling. One is created up front so
  // configuration errors surface before any episode runs.
  {
    std::unique_ptr<runtime::Navigator> probe;
    INTENTNAV_RETURN_IF_ERROR(runtime::Navigator::Create(options.navigator, &probe));
  }

  std::vector<BenchmarkEpisode> results(episodes.size());
  std::vector<runtime::LatencyReport> latency(episodes.size());
  std::vector<std::vector<double>> render_ms(jobs);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mu;
  Status first_error;
  BenchmarkProgress prog;
  prog.total = static_cast<int32_t>(episodes.size());

  // Each worker takes the next episode until none is left or one has failed; the world is
  // kept while consecutive episodes share a house.
  const auto worker = [&](int32_t j) {
    std::unique_ptr<HouseWorld> world;
    const auto fail = [&](const Status& s, const std::string& where) {
      std::lock_guard<std::mutex> lock(mu);
      if (!failed.exchange(true)) first_error = Status(s.code(), where + ": " + s.message());
    };
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= episodes.size() || failed.load()) return;
      const Episode& e = episodes[i];
      if (!world || world->seed() != e.house_seed) {
        world.reset();
        if (const Status s = HouseWorld::Create(e.house_seed, EpisodeOptions{}.body, &world);
            !s.ok())
          return fail(s, "house " + std::to_string(e.house_seed));
      }
      BenchmarkEpisode be;
      if (const Status s =
              RunBenchmarkEpisode(i, e, options, world.get(), &be, &latency[i], &render_ms[j]);
          !s.ok())
        return fail(s, e.episode_id);
      const bool success = be.metrics.success;
      std::lock_guard<std::mutex> lock(mu);
      results[i] = std::move(be);
      ++prog.done;
      prog.successes += success ? 1 : 0;
      prog.elapsed_seconds = std::chrono::duration<double>(Clock::now() - wall0).count();
      if (progress) progress(prog);
    }
  };

  if (jobs == 1) {
    worker(0);
  } else {
    std::vector<std::thread> threads;
    for (int32_t j = 0; j < jobs; ++j) threads.emplace_back(worker, j);
    for (std::thread& t : threads) t.join();
  }
  if (failed.load()) return first_error;

  BenchmarkResult res;
  INTENTNAV_RETURN_IF_ERROR(
      SummariseBenchmark(options, jobs, std::move(results), latency, render_ms, &res));
  res.wall_seconds = std::chrono::duration<double>(Clock::now() - wall0).count();
  *out = std::move(res);
  return Status::Ok();
}

}  // namespace intentnav::sim
