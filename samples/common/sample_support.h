// Shared by every embodiment sample (wheeled_can and the DDS samples): loading an
// embodiment config for the synthetic houses, the episode loop with its progress lines and
// final-map pictures, a Ctrl-C flag and the error line.
#pragma once

#include <csignal>
#include <functional>
#include <string>
#include <vector>

#include "intentnav/runtime/navigator.h"
#include "intentnav/sim/closed_loop/house_world.h"
#include "intentnav/sim/closed_loop/velocity_loop.h"
#include "intentnav/sim/episodes/episode.h"

namespace intentnav::samples {

// Set by the SIGINT/SIGTERM handler InstallStopHandler() installs.
extern volatile std::sig_atomic_t g_stop_requested;
void InstallStopHandler();

struct EmbodimentConfig {
  std::string path;      // navigator YAML
  std::string selector;  // empty: the config's
  // > 0: the map/planner obstacle inflation for the synthetic houses (the FCL footprint
  // stays the config's); <= 0: the config's robot_radius unchanged.
  double sim_inflation_radius = 0.0;
};

struct LoadedEmbodiment {
  runtime::NavigatorOptions navigator;
  double config_robot_radius = 0.0;  // map.robot_radius as the YAML has it
  double camera_height = 0.0;        // m above the floor the config implies
};

// Loads the YAML, applies the selector and the sim inflation. The camera height is the
// camera mount's z above the body frame minus the floor height (map.floor_height, the
// world z of the floor): the sim body frame sits on the floor like the SDK's map frame.
Status LoadEmbodiment(const EmbodimentConfig& config, LoadedEmbodiment* out);

// The final map with the true trajectory, drawn by the benchmark's map renderer.
Status WriteEpisodeMapPng(const runtime::Navigator& nav, const sim::HouseWorld& world,
                          const sim::Episode& e, const sim::VelocityLoopResult& r,
                          const std::string& path);

// "<out_dir>/<prefix>_<episode id with '/' -> '_'>.png"
std::string MapPath(const std::string& out_dir, const std::string& prefix, const sim::Episode& e);

// What a sample adds to the shared episode loop's output.
struct SampleEpisodeHooks {
  // Appended to the progress line printed every 10 s of sim time.
  std::function<std::string(const runtime::UpdateResult& update)> progress;
  // Called on every frame (e.g. a --trace option); may be empty.
  std::function<void(double now, const sim::AgentState& truth, const runtime::UpdateResult&)> frame;
  // The sample's own result lines after the common one (bus / DDS counters).
  std::function<void(const sim::Episode&, const sim::VelocityLoopResult&)> report;
};

// Runs episodes[first..] through `link` (until Ctrl-C), printing the episode, progress,
// the common result line and the hooks' lines, and writing "<out_dir>/<sample>_<id>.png".
// Counts successes and episodes run; an error of the loop itself is returned.
Status RunSampleEpisodes(const char* sample, runtime::Navigator* navigator, sim::HouseWorld* world,
                         const std::vector<sim::Episode>& episodes, int first,
                         const sim::VelocityLoopOptions& options, sim::RobotLink* link,
                         const std::string& out_dir, const SampleEpisodeHooks& hooks,
                         int* successes, int* ran);

int Fail(const char* sample, const std::string& what, const Status& s);

}  // namespace intentnav::samples
