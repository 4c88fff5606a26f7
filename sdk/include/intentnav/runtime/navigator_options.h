// Typed options of a Navigator: one struct per module, aggregated here. Defaults are the
// paper's; config/ fills them from YAML and validates them.
#pragma once

#include <string>

#include "intentnav/candidates/visual_memory.h"
#include "intentnav/core/pose.h"
#include "intentnav/frontier/frontier_extractor.h"
#include "intentnav/map/bev_map.h"
#include "intentnav/map/depth_integrator.h"
#include "intentnav/map/lidar_integrator.h"
#include "intentnav/planning/footprint_checker.h"
#include "intentnav/planning/grid_planner.h"
#include "intentnav/runtime/decision_scheduler.h"
#include "intentnav/runtime/panorama_reprojection.h"
#include "intentnav/runtime/pose_history.h"
#include "intentnav/target/target_verifier.h"

namespace intentnav::runtime {

// Rigid mount of a sensor on the body, as x, y, z (m) and roll, pitch, yaw (rad). For a
// camera this is its body frame (x forward, y left, z up); the optical rotation is added.
struct SensorMount {
  double x = 0.0, y = 0.0, z = 0.0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  Pose3 ToPose() const { return PoseFromXyzRpy(x, y, z, roll, pitch, yaw); }
};

enum class MapWindow : int { kLocal = 0, kGlobal = 1 };

struct SelectionOptions {
  // random | nearest | heading, or a selector module (learned, ...); a plug-in replaces it.
  std::string selector = "nearest";
  // The learned selector's model directory; empty: policy::DefaultModelDir().
  std::string model;
  // The configuration's top-level section named after a module selector (`vlm:` for
  // selector vlm), as YAML text for the module, which checks it; empty when absent.
  std::string module_options;
  uint32_t seed = 0;                // drives Decide() and the random baseline
  double sweep_angle = 2.0 * M_PI;  // rad of the 12-step panoramic start (0 disables it)
  double sweep_tolerance = 0.26;    // rad: a sweep within this of sweep_angle is complete
  // The sweep ends when the body yaw has turned sweep_angle - sweep_tolerance (summed from
  // the poses), or this many s of navigator time (Update's now) after its first update,
  // whichever comes first: a robot that cannot turn would otherwise sweep forever. The
  // timeout is logged (warning). 0: no timeout.
  double sweep_timeout = 60.0;
  // Detections are localised with the depth frame closest in time, if within this window.
  double detection_sync = 0.1;            // s
  std::size_t trajectory_points = 20000;  // BEV trajectory polyline cap (oldest dropped)
  double trajectory_spacing = 0.1;        // m between stored trajectory points
  double field_margin = 2.0;  // m around agent and frontiers of the decision's distance field
  // When no candidate is reachable, the navigator forgets the frontiers the follower gave up
  // (RequestDecision(true)) and the cells MarkCollision marked, and tries again, at most this
  // many times per goal, before reporting EXHAUSTED. Both are guesses made on an older map:
  // a doorway closed by bump marks or a frontier given up from the far side of a room is
  // often reachable now. 0 reports EXHAUSTED at once.
  int recoveries = 5;
  // Selector watchdog. A selection still unanswered when Update() is called with a `now` more
  // than `timeout` seconds after the decision was requested is abandoned (0 disables the
  // watchdog). The clock is the caller's `now` (sim time offline, so runs stay deterministic),
  // never the wall clock. An abandoned, a failing (error or exception) or an invalid answer
  // (wrong size, NaN/inf, negative, not summing to 1) is replaced by the `fallback` baseline's
  // decision on the same candidate set: nearest | heading | random | none (none: Update()
  // returns kTimeout / kSelectorFailed and no waypoint changes).
  double timeout = 2.0;  // s of navigator time
  // Default none: the documented C API / Python contract (a failing plug-in makes that
  // update return SELECTOR_FAILED and no waypoint changes) and their tests rely on it.
  std::string fallback = "none";
};

struct NavigatorOptions {
  map::BevMapOptions map;
  map::DepthIntegratorOptions depth;
  map::LidarIntegratorOptions lidar;
  frontier::FrontierOptions frontier;
  PoseHistoryOptions pose_history;
  SensorMount camera_mount{0.0, 0.0, 0.88, 0.0, 0.0, 0.0};  // Habitat ObjectNav camera height
  SensorMount lidar_mount{};
  MapWindow frontier_window = MapWindow::kGlobal;  // paper appendix D: global avoids crop flicker
  double camera_hfov = 79.0 * M_PI / 180.0;        // rad, drawn as the BEV's FOV cone
  PanoramaViewOptions panorama;                    // equirectangular RGB -> pinhole view
  candidates::VisualMemoryOptions memory;
  target::TargetOptions target;
  SchedulerOptions scheduler;
  planning::PlannerOptions planner;
  planning::FootprintOptions footprint;
  SelectionOptions selection;
};

}  // namespace intentnav::runtime
