#include "intentnav/sim/benchmark/benchmark_report.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

namespace intentnav::sim {
namespace {

using nlohmann::json;

std::string Printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Printf(const char* fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return buf;
}

std::string FormatClock(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = std::lround(seconds);
  return s >= 3600 ? Printf("%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60)
                   : Printf("%ld:%02ld", s / 60, s % 60);
}

json Finite(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json RatioJson(const Ratio& r) { return r.defined() ? json(r.value) : json(nullptr); }

json EndJson(const EpisodeOutcome& o) {
  const runtime::SearchDiagnostics& d = o.search;
  return {{"class", EpisodeEndName(o.end)},
          {"detail", o.detail},
          {"search",
           {{"frontiers", d.frontiers},
            {"given_up", d.given_up},
            {"reachable", d.reachable},
            {"unreachable", d.unreachable},
            {"agent_on_planner_mask", d.agent_on_planner_mask},
            {"bump_cells", d.bump_cells},
            {"behind_bump_marks", d.behind_bump_marks},
            {"recoveries", d.recoveries},
            {"target", d.target}}}};
}

// {"episodes": N, "counts": {end: n}, "details": {"end/detail": n}, "goals": {goal: {...}}}
json FailureTableJson(const FailureTable& t) {
  const auto counts = [](const std::array<int32_t, kEpisodeEndCount>& ends) {
    json c = json::object();
    for (int i = 0; i < kEpisodeEndCount; ++i)
      c[EpisodeEndName(static_cast<EpisodeEnd>(i))] = ends[i];
    return c;
  };
  json goals = json::object();
  for (const auto& [goal, g] : t.goals)
    goals[goal] = {{"episodes", g.episodes}, {"counts", counts(g.ends)}};
  return {{"episodes", t.episodes},
          {"counts", counts(t.ends)},
          {"details", t.details},
          {"goals", goals}};
}

json LatencyJson(const runtime::LatencySummary& s) {
  return {{"count", s.count},
          {"mean_ms", s.mean_ms},
          {"std_ms", s.std_ms},
          {"median_ms", s.median_ms},
          {"max_ms", s.max_ms}};
}

struct LatencyRow {
  const char* name;
  runtime::LatencyModule module;
};
constexpr LatencyRow kLatencyRows[] = {
    {"map update (one depth frame)", runtime::LatencyModule::kMapUpdate},
    {"frontier extraction", runtime::LatencyModule::kFrontiers},
    {"BEV render", runtime::LatencyModule::kRender},
    {"selection (worker)", runtime::LatencyModule::kSelection},
    {"decision cycle (caller)", runtime::LatencyModule::kCycle},
    {"selector: request encoding", runtime::LatencyModule::kSelectorEncode},
    {"selector: network and server", runtime::LatencyModule::kSelectorTransport},
    {"selector: answer parsing", runtime::LatencyModule::kSelectorParse},
};

std::string LatencyLine(const char* name, const runtime::LatencySummary& s) {
  return Printf("| %-32s | %8.3f ± %-8.3f | %8.3f | %8.3f | %9llu |\n", name, s.mean_ms, s.std_ms,
                s.median_ms, s.max_ms, static_cast<unsigned long long>(s.count));
}

}  // namespace

std::string FormatResultsTable(const BenchmarkResult& r) {
  const AggregateMetrics& a = r.aggregate;
  std::string s = Printf(
      "closed-loop ObjectNav, selector %s: %d episodes, mean %.1f actions, wall %.1f s on %d "
      "job%s\n",
      r.selector.c_str(), a.episodes, r.mean_actions, r.wall_seconds, r.jobs,
      r.jobs == 1 ? "" : "s");
  s += "| selector | episodes | SR % | SPL % | SoftSPL % | DTG m | ECR % | LSR % | PMR % | RRR % | "
       "commit % | actions | blocked % |\n";
  s += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  s += Printf(
      "| %s | %d | %.1f | %.1f | %.1f | %.2f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n",
      r.selector.c_str(), a.episodes, a.success_rate, a.spl, a.soft_spl, a.dtg, 100.0 * a.ecr,
      100.0 * a.lsr, 100.0 * a.pmr, 100.0 * a.rrr, 100.0 * a.commit_rate, r.mean_actions,
      100.0 * r.blocked_rate);
  s += Printf(
      "DTG over %d episodes with a finite distance (%d unreachable); ratios are means over the "
      "episodes where defined (ECR %d, LSR %d, PMR %d, RRR %d, commit %d); blocked: forward "
      "moves that collided, of all actions\n",
      a.episodes - a.dtg_unreachable, a.dtg_unreachable, a.ecr_episodes, a.lsr_episodes,
      a.pmr_episodes, a.rrr_episodes, a.commit_rate_episodes);
  if (r.errored_episodes > 0) {
    s += Printf("%d episode%s ended early by a navigator error (counted as failures):\n",
                r.errored_episodes, r.errored_episodes == 1 ? "" : "s");
    for (const BenchmarkEpisode& e : r.episodes) {
      if (!e.error.empty())
        s += Printf("  %s (action %d): %s\n", e.episode_id.c_str(), e.actions, e.error.c_str());
    }
  }
  if (r.decision_timeouts > 0) {
    int32_t affected = 0;
    for (const BenchmarkEpisode& e : r.episodes) affected += e.decision_timeouts > 0 ? 1 : 0;
    s += Printf(
        "warning: %d wait%s for a decision ran past the decision timeout (wall time) in %d "
        "episode%s; those went on with the previous waypoint, so they depend on machine load "
        "(an overloaded machine or a slow selector)\n",
        r.decision_timeouts, r.decision_timeouts == 1 ? "" : "s", affected,
        affected == 1 ? "" : "s");
  }
  return s;
}

std::string FormatFailureTable(const FailureTable& t) {
  const auto Share = [](int32_t n, int32_t of) { return of > 0 ? 100.0 * n / of : 0.0; };
  std::string s = Printf("how the %d episodes ended (share of all episodes)\n", t.episodes);
  s += "| end | episodes | % |\n|---|---:|---:|\n";
  for (int i = 0; i < kEpisodeEndCount; ++i) {
    const std::string name = EpisodeEndName(static_cast<EpisodeEnd>(i));
    s += Printf("| %s | %d | %.1f |\n", name.c_str(), t.ends[i], Share(t.ends[i], t.episodes));
    for (const auto& [key, n] : t.details) {
      if (key.compare(0, name.size() + 1, name + "/") != 0) continue;
      s += Printf("| &nbsp;&nbsp;%s | %d | %.1f |\n", key.c_str() + name.size() + 1, n,
                  Share(n, t.episodes));
    }
  }
  s += "\nby goal category (SR and each failure as % of that goal's episodes)\n";
  s += "| goal | episodes | SR % | stop near | false target | follower stop | exhausted | out of "
       "actions | error |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [goal, g] : t.goals) {
    s += Printf("| %s | %d |", goal.c_str(), g.episodes);
    for (int i = 0; i < kEpisodeEndCount; ++i) s += Printf(" %.1f |", Share(g.ends[i], g.episodes));
    s += "\n";
  }
  return s;
}

std::string FormatLatencyTable(const BenchmarkResult& r) {
  std::string s = Printf(
      "per-module latency over %zu episodes (ms; navigator medians are count-weighted means of "
      "the episodes' medians)\n",
      r.episodes.size());
  s += Printf("| %-32s | %-19s | %8s | %8s | %9s |\n", "module", "mean ± std", "median", "max",
              "count");
  s += "|---|---|---:|---:|---:|\n";
  for (const LatencyRow& row : kLatencyRows) {
    // A selector's stages only for selectors that report them (a served VLM).
    const bool stage = row.module >= runtime::LatencyModule::kSelectorEncode;
    if (!stage || r.latency[row.module].count > 0)
      s += LatencyLine(row.name, r.latency[row.module]);
  }
  s += LatencyLine("sim RGB-D + semantic render", r.sim_render);
  return s;
}

std::string FormatProgressLine(const BenchmarkProgress& p, int bar_width) {
  bar_width = std::max(1, bar_width);
  const double f = p.total > 0 ? static_cast<double>(p.done) / p.total : 0.0;
  const int filled = static_cast<int>(std::floor(f * bar_width + 1e-9));
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(bar_width - filled), '.');
  const double sr = p.done > 0 ? 100.0 * p.successes / p.done : 0.0;
  const double eta = p.done > 0 ? p.elapsed_seconds / p.done * (p.total - p.done) : std::nan("");
  return Printf("[%s] %d/%d episodes  SR %5.1f%%  elapsed %s  ETA %s", bar.c_str(), p.done, p.total,
                sr, FormatClock(p.elapsed_seconds).c_str(), FormatClock(eta).c_str());
}

Status WriteBenchmarkJson(const BenchmarkResult& r, const BenchmarkRequest* req,
                          const std::string& path) {
  json root;
  if (req != nullptr) {
    root["request"] = {{"episodes_file", req->episodes_file},
                       {"split", req->split},
                       {"houses", req->houses},
                       {"episodes_per_house", req->episodes_per_house},
                       {"selector", req->selector},
                       {"config", req->config},
                       {"limit", req->limit},
                       {"seed", req->seed},
                       {"jobs", req->jobs},
                       {"step_seconds", req->step_seconds},
                       {"sensor_noise", req->sensor_noise},
                       {"video_episodes", req->video_episodes}};
  }
  const AggregateMetrics& a = r.aggregate;
  root["selector"] = r.selector;
  root["wall_seconds"] = r.wall_seconds;
  root["jobs"] = r.jobs;
  root["errored_episodes"] = r.errored_episodes;
  root["decision_timeouts"] = r.decision_timeouts;
  root["units"] =
      "aggregate success_rate/spl/soft_spl in percent, per-episode spl/soft_spl and all ratios "
      "as fractions, distances in m, latency in ms";
  root["aggregate"] = {{"episodes", a.episodes},
                       {"success_rate", a.success_rate},
                       {"spl", a.spl},
                       {"soft_spl", a.soft_spl},
                       {"dtg", a.dtg},
                       {"dtg_unreachable", a.dtg_unreachable},
                       {"ecr", a.ecr},
                       {"lsr", a.lsr},
                       {"pmr", a.pmr},
                       {"rrr", a.rrr},
                       {"commit_rate", a.commit_rate},
                       {"ecr_episodes", a.ecr_episodes},
                       {"lsr_episodes", a.lsr_episodes},
                       {"pmr_episodes", a.pmr_episodes},
                       {"rrr_episodes", a.rrr_episodes},
                       {"commit_rate_episodes", a.commit_rate_episodes},
                       {"mean_actions", r.mean_actions},
                       {"blocked_rate", r.blocked_rate}};
  json lat;
  for (const LatencyRow& row : kLatencyRows)
    lat[runtime::LatencyModuleName(row.module)] = LatencyJson(r.latency[row.module]);
  root["latency"] = lat;
  root["sim_render"] = LatencyJson(r.sim_render);
  json eps = json::array();
  for (const BenchmarkEpisode& e : r.episodes) {
    const EpisodeMetrics& m = e.metrics;
    json je = {{"episode_id", e.episode_id},
               {"scene_id", e.scene_id},
               {"house_seed", e.house_seed},
               {"object_category", e.object_category},
               {"geodesic_distance", e.geodesic_distance},
               {"called_stop", m.called_stop},
               {"success", m.success},
               {"spl", m.spl},
               {"soft_spl", m.soft_spl},
               {"dtg", Finite(m.dtg)},
               {"path_length", m.path_length},
               {"final_view_point_distance", Finite(m.final_view_point_distance)},
               {"ecr", RatioJson(m.ecr)},
               {"lsr", RatioJson(m.lsr)},
               {"pmr", RatioJson(m.pmr)},
               {"rrr", RatioJson(m.rrr)},
               {"commit_rate", RatioJson(m.commit_rate)},
               {"actions", e.actions},
               {"decisions", e.decisions},
               {"collisions", e.collisions},
               {"forced_decisions", e.forced_decisions},
               {"decision_timeouts", e.decision_timeouts},
               {"final_state", runtime::NavStateName(e.final_state)},
               {"target_accepted", e.target_accepted},
               {"wall_seconds", e.wall_seconds},
               {"render_ms_mean", e.render_ms_mean},
               {"end", EndJson(e.outcome)}};
    if (!e.map_png.empty()) je["map_png"] = e.map_png;
    if (!e.video.empty()) je["video"] = e.video;
    if (!e.error.empty()) je["error"] = e.error;
    eps.push_back(std::move(je));
  }
  root["episodes"] = std::move(eps);
  root["ends"] = FailureTableJson(r.ends);
  std::ofstream out(path);
  if (!out) return Status(StatusCode::kIo, "cannot write '" + path + "'");
  out << root.dump(1) << "\n";
  return out ? Status::Ok() : Status(StatusCode::kIo, "write to '" + path + "' failed");
}

}  // namespace intentnav::sim
