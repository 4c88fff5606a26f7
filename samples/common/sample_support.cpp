#include "sample_support.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "intentnav/config/yaml_config.h"
#include "intentnav/sim/benchmark/episode_media.h"

namespace intentnav::samples {

volatile std::sig_atomic_t g_stop_requested = 0;

namespace {
void OnStopSignal(int) { g_stop_requested = 1; }
}  // namespace

void InstallStopHandler() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}

Status LoadEmbodiment(const EmbodimentConfig& config, LoadedEmbodiment* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "out is null");
  LoadedEmbodiment e;
  INTENTNAV_RETURN_IF_ERROR(config::LoadNavigatorOptionsFile(config.path, &e.navigator));
  if (!config.selector.empty()) e.navigator.selection.selector = config.selector;
  e.config_robot_radius = e.navigator.map.robot_radius;
  if (config.sim_inflation_radius > 0.0) {
    e.navigator.map.robot_radius = config.sim_inflation_radius;
    e.navigator.planner.robot_radius = config.sim_inflation_radius;
  }
  e.camera_height = e.navigator.camera_mount.z - e.navigator.depth.bands.floor_height;
  if (!(e.camera_height > 0.05 && e.camera_height < 3.0))
    return Status(StatusCode::kInvalidArgument, "camera height implied by " + config.path + " is " +
                                                    std::to_string(e.camera_height) +
                                                    " m, outside (0.05, 3) m");
  *out = std::move(e);
  return Status::Ok();
}

Status WriteEpisodeMapPng(const runtime::Navigator& nav, const sim::HouseWorld& world,
                          const sim::Episode& e, const sim::VelocityLoopResult& r,
                          const std::string& path) {
  sim::ClosedLoopResult view;
  for (const sim::TrajectoryStep& ts : r.trajectory.steps) {
    view.recorded.steps.push_back({ts.action, sim::AgentState{{ts.x, ts.y}, ts.yaw}});
  }
  view.metrics = r.metrics;
  view.final_state = r.final_state;
  view.actions = r.frames;
  return sim::WriteEpisodeMap(nav, world.house(), e, view, path);
}

std::string MapPath(const std::string& out_dir, const std::string& prefix, const sim::Episode& e) {
  std::string name = e.episode_id;
  std::replace(name.begin(), name.end(), '/', '_');
  return out_dir + "/" + prefix + "_" + name + ".png";
}

Status RunSampleEpisodes(const char* sample, runtime::Navigator* nav, sim::HouseWorld* world,
                         const std::vector<sim::Episode>& episodes, int first,
                         const sim::VelocityLoopOptions& vo, sim::RobotLink* link,
                         const std::string& out_dir, const SampleEpisodeHooks& hooks,
                         int* successes, int* ran) {
  if (nav == nullptr || world == nullptr || link == nullptr || successes == nullptr ||
      ran == nullptr)
    return Status(StatusCode::kNullArgument, "sample episodes: null argument");
  *successes = *ran = 0;
  std::filesystem::create_directories(out_dir);
  for (int i = std::max(first, 0); i < static_cast<int>(episodes.size()) && !g_stop_requested;
       ++i) {
    const sim::Episode& e = episodes[static_cast<std::size_t>(i)];
    std::printf("episode %s: find %s, %.1f m (geodesic) from the start\n", e.episode_id.c_str(),
                e.object_category.c_str(), e.geodesic_distance);
    std::fflush(stdout);
    double next_report = 10.0;
    sim::VelocityLoopResult r;
    INTENTNAV_RETURN_IF_ERROR(sim::RunVelocityEpisode(
        nav, world, e, vo, link, &r,
        [&](double now, const sim::AgentState& truth, const runtime::UpdateResult& u,
            const sim::RenderedFrame&, runtime::Navigator*) {
          if (hooks.frame) hooks.frame(now, truth, u);
          if (now + 1e-9 < next_report) return;
          next_report += 10.0;
          const std::string extra = hooks.progress ? hooks.progress(u) : std::string();
          std::printf("  t=%5.1f s  %-10s at (%.2f, %.2f)  %s\n", now,
                      runtime::NavStateName(u.state), truth.position.x(), truth.position.y(),
                      extra.c_str());
          std::fflush(stdout);
        }));
    ++*ran;
    *successes += r.metrics.success ? 1 : 0;
    std::printf("  -> %s  %s  SPL %.2f  %.1f s sim, %.1f s wall  path %.1f m  decisions %d\n",
                r.metrics.success ? "SUCCESS" : "FAILURE", runtime::NavStateName(r.final_state),
                r.metrics.spl, r.sim_seconds, r.wall_seconds, r.path_length, r.decisions);
    if (hooks.report) hooks.report(e, r);
    if (!r.navigator_error.ok())
      std::printf("     stopped by: %s\n", r.navigator_error.message().c_str());
    const std::string png = MapPath(out_dir, sample, e);
    if (Status w = WriteEpisodeMapPng(*nav, *world, e, r, png); w.ok()) {
      std::printf("     map: %s\n", png.c_str());
    } else {
      std::printf("     map not written: %s\n", w.message().c_str());
    }
    std::fflush(stdout);
  }
  std::printf("%d of %d episodes succeeded\n", *successes, *ran);
  return Status::Ok();
}

int Fail(const char* sample, const std::string& what, const Status& s) {
  std::fprintf(stderr, "%s: %s: %s (%s)\n", sample, what.c_str(), s.message().c_str(),
               StatusCodeName(s.code()));
  return 1;
}

}  // namespace intentnav::samples
