#include "intentnav/config/yaml_config.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "intentnav/config/config_file.h"
#include "intentnav/config/yaml_section.h"
#include "intentnav/policy/selector_module.h"

namespace intentnav::config {
namespace {

using runtime::NavigatorOptions;

Status GetMount(Section& parent, const char* key, runtime::SensorMount* mount) {
  Section s = parent.Sub(key);
  INTENTNAV_RETURN_IF_ERROR(s.Check());
  INTENTNAV_RETURN_IF_ERROR(s.Get("x", &mount->x));
  INTENTNAV_RETURN_IF_ERROR(s.Get("y", &mount->y));
  INTENTNAV_RETURN_IF_ERROR(s.Get("z", &mount->z));
  INTENTNAV_RETURN_IF_ERROR(s.Get("roll", &mount->roll));
  INTENTNAV_RETURN_IF_ERROR(s.Get("pitch", &mount->pitch));
  INTENTNAV_RETURN_IF_ERROR(s.Get("yaw", &mount->yaw));
  return s.Finish();
}

template <typename T>
Status CheckCategoryKeys(const std::map<std::string, T>& map,
                         const std::vector<std::string>& categories, const char* key) {
  for (const auto& kv : map) {
    if (std::find(categories.begin(), categories.end(), kv.first) == categories.end()) {
      return Status(StatusCode::kConfigUnknownKey, std::string(key) + ": " + QuotedKey(kv.first) +
                                                       " is not one of target.categories");
    }
  }
  return Status::Ok();
}

Status Parse(const YAML::Node& root, NavigatorOptions* o) {
  Section top(root, "");
  INTENTNAV_RETURN_IF_ERROR(top.Check());

  Section m = top.Sub("map");
  INTENTNAV_RETURN_IF_ERROR(m.Check());
  INTENTNAV_RETURN_IF_ERROR(m.Get("resolution", &o->map.resolution));
  INTENTNAV_RETURN_IF_ERROR(m.Get("local_window", &o->map.local_window));
  INTENTNAV_RETURN_IF_ERROR(m.Get("global_window", &o->map.global_window));
  INTENTNAV_RETURN_IF_ERROR(m.Get("robot_radius", &o->map.robot_radius));
  INTENTNAV_RETURN_IF_ERROR(m.Get("footprint_marks_explored", &o->map.footprint_marks_explored));
  INTENTNAV_RETURN_IF_ERROR(m.Get("trajectory_max_gap", &o->map.trajectory_max_gap));
  INTENTNAV_RETURN_IF_ERROR(m.Get("floor_height", &o->depth.bands.floor_height));
  INTENTNAV_RETURN_IF_ERROR(m.Get("floor_band", &o->depth.bands.floor_band));
  INTENTNAV_RETURN_IF_ERROR(m.Get("obstacle_top", &o->depth.bands.obstacle_top));
  INTENTNAV_RETURN_IF_ERROR(m.Finish());

  Section d = top.Sub("depth");
  INTENTNAV_RETURN_IF_ERROR(d.Check());
  INTENTNAV_RETURN_IF_ERROR(d.Get("min_range", &o->depth.filter.min_range));
  INTENTNAV_RETURN_IF_ERROR(d.Get("max_range", &o->depth.filter.max_range));
  INTENTNAV_RETURN_IF_ERROR(d.Get("max_hole_px", &o->depth.filter.max_hole_px));
  INTENTNAV_RETURN_IF_ERROR(d.Get("column_completion", &o->depth.filter.column_completion));
  INTENTNAV_RETURN_IF_ERROR(
      d.Get("completion_min_foreground", &o->depth.filter.completion_min_foreground));
  INTENTNAV_RETURN_IF_ERROR(d.Get("completion_min_jump", &o->depth.filter.completion_min_jump));
  INTENTNAV_RETURN_IF_ERROR(d.Get("near_field", &o->depth.near_field.enabled));
  INTENTNAV_RETURN_IF_ERROR(d.Get("near_field_bin", &o->depth.near_field.bin_width));
  INTENTNAV_RETURN_IF_ERROR(d.Get("near_field_range", &o->depth.near_field.max_range));
  INTENTNAV_RETURN_IF_ERROR(d.Finish());

  Section c = top.Sub("camera");
  INTENTNAV_RETURN_IF_ERROR(c.Check());
  INTENTNAV_RETURN_IF_ERROR(GetMount(c, "mount", &o->camera_mount));
  INTENTNAV_RETURN_IF_ERROR(c.Get("hfov", &o->camera_hfov));
  INTENTNAV_RETURN_IF_ERROR(c.Finish());

  Section l = top.Sub("lidar");
  INTENTNAV_RETURN_IF_ERROR(l.Check());
  INTENTNAV_RETURN_IF_ERROR(l.Get("sector", &o->lidar.sector));
  INTENTNAV_RETURN_IF_ERROR(l.Get("sector_yaw_offset", &o->lidar.sector_yaw_offset));
  INTENTNAV_RETURN_IF_ERROR(l.Get("band_min", &o->lidar.band_min));
  INTENTNAV_RETURN_IF_ERROR(l.Get("band_max", &o->lidar.band_max));
  INTENTNAV_RETURN_IF_ERROR(l.Get("min_range", &o->lidar.min_range));
  INTENTNAV_RETURN_IF_ERROR(l.Get("max_range", &o->lidar.max_range));
  INTENTNAV_RETURN_IF_ERROR(l.Get("speckle_voxel", &o->lidar.speckle_voxel));
  INTENTNAV_RETURN_IF_ERROR(l.Get("speckle_min_points", &o->lidar.speckle_min_points));
  INTENTNAV_RETURN_IF_ERROR(GetMount(l, "mount", &o->lidar_mount));
  INTENTNAV_RETURN_IF_ERROR(l.Finish());

  Section f = top.Sub("frontier");
  INTENTNAV_RETURN_IF_ERROR(f.Check());
  std::string window = o->frontier_window == runtime::MapWindow::kGlobal ? "global" : "local";
  INTENTNAV_RETURN_IF_ERROR(f.Get("window", &window));
  if (window == "global") {
    o->frontier_window = runtime::MapWindow::kGlobal;
  } else if (window == "local") {
    o->frontier_window = runtime::MapWindow::kLocal;
  } else {
    return Status(StatusCode::kConfigInvalidValue, "frontier.window: must be global or local");
  }
  INTENTNAV_RETURN_IF_ERROR(f.Get("obstacle_dilation", &o->frontier.obstacle_dilation));
  INTENTNAV_RETURN_IF_ERROR(f.Get("close_explored", &o->frontier.close_explored));
  INTENTNAV_RETURN_IF_ERROR(f.Get("min_cells", &o->frontier.min_cells));
  INTENTNAV_RETURN_IF_ERROR(f.Get("min_robot_distance", &o->frontier.min_robot_distance));
  INTENTNAV_RETURN_IF_ERROR(f.Get("merge_distance", &o->frontier.merge_distance));
  INTENTNAV_RETURN_IF_ERROR(f.Get("max_count", &o->frontier.max_count));
  INTENTNAV_RETURN_IF_ERROR(f.Get("border_margin", &o->frontier.border_margin));
  INTENTNAV_RETURN_IF_ERROR(f.Get("seed_search_radius", &o->frontier.seed_search_radius));
  INTENTNAV_RETURN_IF_ERROR(f.Finish());

  Section sel = top.Sub("selection");
  INTENTNAV_RETURN_IF_ERROR(sel.Check());
  INTENTNAV_RETURN_IF_ERROR(sel.Get("selector", &o->selection.selector));
  INTENTNAV_RETURN_IF_ERROR(sel.Get("model", &o->selection.model));
  INTENTNAV_RETURN_IF_ERROR(sel.Get("seed", &o->selection.seed));
  INTENTNAV_RETURN_IF_ERROR(sel.Get("sweep_angle", &o->selection.sweep_angle));
  INTENTNAV_RETURN_IF_ERROR(sel.Get("detection_sync", &o->selection.detection_sync));
  INTENTNAV_RETURN_IF_ERROR(sel.Get("field_margin", &o->selection.field_margin));
  INTENTNAV_RETURN_IF_ERROR(sel.Get("trajectory_points", &o->selection.trajectory_points));
  INTENTNAV_RETURN_IF_ERROR(sel.Get("timeout", &o->selection.timeout));
  INTENTNAV_RETURN_IF_ERROR(sel.Get("sweep_timeout", &o->selection.sweep_timeout));
  INTENTNAV_RETURN_IF_ERROR(sel.Get("fallback", &o->selection.fallback));
  INTENTNAV_RETURN_IF_ERROR(sel.Get("recoveries", &o->selection.recoveries));
  INTENTNAV_RETURN_IF_ERROR(sel.Finish());

  Section sc = top.Sub("scheduler");
  INTENTNAV_RETURN_IF_ERROR(sc.Check());
  INTENTNAV_RETURN_IF_ERROR(sc.Get("reach_distance", &o->scheduler.reach_distance));
  INTENTNAV_RETURN_IF_ERROR(sc.Get("period", &o->scheduler.period));
  INTENTNAV_RETURN_IF_ERROR(sc.Get("stop_distance", &o->scheduler.stop_distance));
  INTENTNAV_RETURN_IF_ERROR(sc.Finish());

  Section t = top.Sub("target");
  INTENTNAV_RETURN_IF_ERROR(t.Check());
  INTENTNAV_RETURN_IF_ERROR(t.GetStrings("categories", &o->target.categories));
  INTENTNAV_RETURN_IF_ERROR(t.GetMap("aliases", &o->target.aliases));
  INTENTNAV_RETURN_IF_ERROR(t.GetMap("category_max_shift", &o->target.category_max_shift));
  // A map the file gives is keyed by category: a name outside the categories is a typo.
  if (t.Has("aliases")) {
    INTENTNAV_RETURN_IF_ERROR(
        CheckCategoryKeys(o->target.aliases, o->target.categories, "target.aliases"));
  }
  if (t.Has("category_max_shift")) {
    INTENTNAV_RETURN_IF_ERROR(CheckCategoryKeys(o->target.category_max_shift, o->target.categories,
                                                "target.category_max_shift"));
  }
  INTENTNAV_RETURN_IF_ERROR(t.Get("detection_threshold", &o->target.detection_threshold));
  INTENTNAV_RETURN_IF_ERROR(t.Get("acceptance_threshold", &o->target.acceptance_threshold));
  INTENTNAV_RETURN_IF_ERROR(t.Get("buffer_frames", &o->target.buffer_frames));
  INTENTNAV_RETURN_IF_ERROR(t.Get("min_positives", &o->target.min_positives));
  INTENTNAV_RETURN_IF_ERROR(t.Get("voxel", &o->target.voxel));
  INTENTNAV_RETURN_IF_ERROR(t.Get("min_component_voxels", &o->target.min_component_voxels));
  INTENTNAV_RETURN_IF_ERROR(t.Get("max_below_agent", &o->target.max_below_agent));
  INTENTNAV_RETURN_IF_ERROR(t.Get("step", &o->target.step));
  INTENTNAV_RETURN_IF_ERROR(t.Get("max_shift", &o->target.max_shift));
  INTENTNAV_RETURN_IF_ERROR(t.Get("n_miss", &o->target.n_miss));
  INTENTNAV_RETURN_IF_ERROR(t.Get("occlusion_margin", &o->target.occlusion_margin));
  INTENTNAV_RETURN_IF_ERROR(t.Get("approach_distance", &o->target.approach_distance));
  INTENTNAV_RETURN_IF_ERROR(t.Finish());

  Section pl = top.Sub("planner");
  INTENTNAV_RETURN_IF_ERROR(pl.Check());
  INTENTNAV_RETURN_IF_ERROR(pl.Get("robot_radius", &o->planner.robot_radius));
  INTENTNAV_RETURN_IF_ERROR(pl.Get("unknown_traversable", &o->planner.unknown_traversable));
  INTENTNAV_RETURN_IF_ERROR(pl.Get("close_explored", &o->planner.close_explored));
  INTENTNAV_RETURN_IF_ERROR(pl.Get("snap_radius", &o->planner.snap_radius));
  INTENTNAV_RETURN_IF_ERROR(pl.Get("min_region_area", &o->planner.min_region_area));
  INTENTNAV_RETURN_IF_ERROR(pl.Get("clearance", &o->planner.clearance));
  INTENTNAV_RETURN_IF_ERROR(pl.Get("clearance_weight", &o->planner.clearance_weight));
  Section fp = pl.Sub("footprint");
  INTENTNAV_RETURN_IF_ERROR(fp.Check());
  std::string shape = o->footprint.shape == planning::FootprintShape::kBox ? "box" : "cylinder";
  INTENTNAV_RETURN_IF_ERROR(fp.Get("shape", &shape));
  if (shape == "box") {
    o->footprint.shape = planning::FootprintShape::kBox;
  } else if (shape == "cylinder") {
    o->footprint.shape = planning::FootprintShape::kCylinder;
  } else {
    return Status(StatusCode::kConfigInvalidValue,
                  "planner.footprint.shape: must be box or cylinder");
  }
  INTENTNAV_RETURN_IF_ERROR(fp.Get("length", &o->footprint.length));
  INTENTNAV_RETURN_IF_ERROR(fp.Get("width", &o->footprint.width));
  INTENTNAV_RETURN_IF_ERROR(fp.Get("radius", &o->footprint.radius));
  INTENTNAV_RETURN_IF_ERROR(fp.Get("height", &o->footprint.height));
  INTENTNAV_RETURN_IF_ERROR(fp.Get("margin", &o->footprint.margin));
  INTENTNAV_RETURN_IF_ERROR(fp.Finish());
  INTENTNAV_RETURN_IF_ERROR(pl.Finish());

  Section vm = top.Sub("memory");
  INTENTNAV_RETURN_IF_ERROR(vm.Check());
  INTENTNAV_RETURN_IF_ERROR(vm.Get("key_resolution", &o->memory.key_resolution));
  INTENTNAV_RETURN_IF_ERROR(vm.Get("stored_width", &o->memory.stored_width));
  INTENTNAV_RETURN_IF_ERROR(vm.Get("jpeg_quality", &o->memory.jpeg_quality));
  INTENTNAV_RETURN_IF_ERROR(vm.Get("max_entries", &o->memory.max_entries));
  INTENTNAV_RETURN_IF_ERROR(vm.Get("max_bytes", &o->memory.max_bytes));
  INTENTNAV_RETURN_IF_ERROR(vm.Finish());

  Section p = top.Sub("pose_history");
  INTENTNAV_RETURN_IF_ERROR(p.Check());
  INTENTNAV_RETURN_IF_ERROR(p.Get("capacity", &o->pose_history.capacity));
  INTENTNAV_RETURN_IF_ERROR(p.Get("max_extrapolation", &o->pose_history.max_extrapolation));
  INTENTNAV_RETURN_IF_ERROR(p.Get("max_interpolation_gap", &o->pose_history.max_interpolation_gap));
  INTENTNAV_RETURN_IF_ERROR(p.Get("max_time_jump", &o->pose_history.max_time_jump));
  INTENTNAV_RETURN_IF_ERROR(p.Finish());

  // A selector module's own section (`vlm:` with selection.selector: vlm) goes to the module
  // as YAML text; only the configured module's, so a mistyped section still fails.
  const std::string& module = o->selection.selector;
  if (!policy::IsBuiltinSelector(module) && policy::IsSelectorModuleName(module) &&
      top.Has(module.c_str())) {
    Section section = top.Sub(module.c_str());
    INTENTNAV_RETURN_IF_ERROR(section.Check());
    YAML::Emitter emitter;
    emitter << root[module];
    o->selection.module_options = emitter.c_str();
  }
  return top.Finish();
}

// Range check helper: `ok` false produces a kConfigInvalidValue naming the key.
Status Require(bool ok, const char* key, const std::string& rule) {
  if (ok) return Status::Ok();
  return Status(StatusCode::kConfigInvalidValue, std::string(key) + ": must be " + rule);
}

bool Between(double v, double lo, double hi) { return v >= lo && v <= hi; }  // false for NaN

// The grid and the depth height bands (map.* keys in the file): every layer is sized by them.
Status ValidateMap(const NavigatorOptions& o) {
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(o.map.resolution, 0.005, 1.0), "map.resolution", "in [0.005, 1] m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(o.map.local_window >= 16 && o.map.local_window <= 8192 && o.map.local_window % 2 == 0,
              "map.local_window", "an even number of cells in [16, 8192]"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(o.map.global_window >= o.map.local_window && o.map.global_window <= 16384 &&
                  o.map.global_window % 2 == 0,
              "map.global_window", "an even number of cells in [local_window, 16384]"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(o.map.robot_radius, 0.0, 2.0), "map.robot_radius", "in [0, 2] m"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(o.map.trajectory_max_gap, 0.0, 100.0),
                                    "map.trajectory_max_gap", "in [0, 100] m"));
  const auto& b = o.depth.bands;
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(b.floor_height, -100.0, 100.0), "map.floor_height", "in [-100, 100] m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(b.floor_band, 0.0, 2.0), "map.floor_band", "in [0, 2] m"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(b.obstacle_top, b.floor_band, 10.0), "map.obstacle_top",
                                    "in [floor_band, 10] m"));
  return Status::Ok();
}

// Depth filter and near-field ranges: a minimum above the maximum would drop every pixel.
Status ValidateDepth(const NavigatorOptions& o) {
  const auto& f = o.depth.filter;
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(f.min_range, 0.0, 100.0), "depth.min_range", "in [0, 100] m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(f.max_range, f.min_range, 100.0) && f.max_range > f.min_range,
              "depth.max_range", "greater than depth.min_range and at most 100 m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(f.max_hole_px >= 0 && f.max_hole_px <= 64, "depth.max_hole_px", "in [0, 64] pixels"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(f.completion_min_foreground, 0.0, 100.0),
                                    "depth.completion_min_foreground", "in [0, 100] m"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(f.completion_min_jump, 0.0, 100.0),
                                    "depth.completion_min_jump", "in [0, 100] m"));
  const auto& nf = o.depth.near_field;
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(nf.bin_width, 1e-3, M_PI), "depth.near_field_bin", "in [0.001, pi] rad"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(nf.max_range, 0.0, 20.0), "depth.near_field_range", "in [0, 20] m"));
  return Status::Ok();
}

// LiDAR sector, band and ranges: a band or range the wrong way round would keep no return.
Status ValidateLidar(const NavigatorOptions& o) {
  const auto& l = o.lidar;
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(l.sector, 1e-3, 2.0 * M_PI + 1e-9), "lidar.sector", "in (0, 2 pi] rad"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(l.sector_yaw_offset, -2.0 * M_PI, 2.0 * M_PI),
                                    "lidar.sector_yaw_offset", "in [-2 pi, 2 pi] rad"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(l.band_min, -10.0, 10.0), "lidar.band_min", "in [-10, 10] m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(l.band_max, l.band_min, 10.0) && l.band_max > l.band_min, "lidar.band_max",
              "greater than lidar.band_min and at most 10 m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(l.min_range, 0.0, 10.0), "lidar.min_range", "in [0, 10] m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(l.max_range, l.min_range, 200.0) && l.max_range > l.min_range,
              "lidar.max_range", "greater than lidar.min_range and at most 200 m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(l.speckle_voxel, 0.01, 10.0), "lidar.speckle_voxel", "in [0.01, 10] m"));
  INTENTNAV_RETURN_IF_ERROR(Require(l.speckle_min_points >= 0 && l.speckle_min_points <= 1000,
                                    "lidar.speckle_min_points", "in [0, 1000]"));
  return Status::Ok();
}

// Frontier filters; max_count is capped by the 32 candidate IDs the policy has.
Status ValidateFrontier(const NavigatorOptions& o) {
  const auto& fr = o.frontier;
  INTENTNAV_RETURN_IF_ERROR(Require(Between(fr.obstacle_dilation, 0.0, 2.0),
                                    "frontier.obstacle_dilation", "in [0, 2] m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(fr.min_cells >= 1 && fr.min_cells <= 100000, "frontier.min_cells", "in [1, 100000]"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(fr.min_robot_distance, 0.0, 20.0),
                                    "frontier.min_robot_distance", "in [0, 20] m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(fr.merge_distance, 0.0, 20.0), "frontier.merge_distance", "in [0, 20] m"));
  INTENTNAV_RETURN_IF_ERROR(Require(fr.max_count >= 1 && fr.max_count <= 32, "frontier.max_count",
                                    "in [1, 32] (32 candidate IDs are reserved)"));
  INTENTNAV_RETURN_IF_ERROR(Require(fr.border_margin >= 0 && fr.border_margin <= 64,
                                    "frontier.border_margin", "in [0, 64] cells"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(fr.seed_search_radius, 0.0, 5.0),
                                    "frontier.seed_search_radius", "in [0, 5] m"));
  return Status::Ok();
}

// Pose-history bounds decide which frame stamps can be placed on the map.
Status ValidatePoseHistory(const NavigatorOptions& o) {
  INTENTNAV_RETURN_IF_ERROR(
      Require(o.pose_history.capacity >= 2 && o.pose_history.capacity <= 100000,
              "pose_history.capacity", "in [2, 100000]"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(o.pose_history.max_extrapolation, 0.0, 10.0),
                                    "pose_history.max_extrapolation", "in [0, 10] s"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(o.pose_history.max_interpolation_gap, 0.0, 60.0),
                                    "pose_history.max_interpolation_gap", "in [0, 60] s"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(o.pose_history.max_time_jump, 0.01, 1e9),
                                    "pose_history.max_time_jump", "in [0.01, 1e9] s"));
  return Status::Ok();
}

// The camera FOV is drawn as the BEV's cone, which needs an angle below pi.
Status ValidateCamera(const NavigatorOptions& o) {
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(o.camera_hfov, 0.1, M_PI - 0.01), "camera.hfov", "in [0.1, pi) rad"));
  return Status::Ok();
}

// Selector and fallback names are checked here, so a typo fails when the options are read.
Status ValidateSelection(const NavigatorOptions& o) {
  const auto& se = o.selection;
  // A name that is not a baseline is a selector module, found when the navigator is made.
  INTENTNAV_RETURN_IF_ERROR(Require(
      policy::IsBuiltinSelector(se.selector) || policy::IsSelectorModuleName(se.selector),
      "selection.selector",
      "random, nearest, heading, or a module name ([a-z][a-z0-9_]*, at most 32 characters)"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(se.sweep_angle, 0.0, 4.0 * M_PI),
                                    "selection.sweep_angle", "in [0, 4 pi] rad"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(se.sweep_tolerance, 0.0, M_PI),
                                    "selection.sweep_tolerance", "in [0, pi] rad"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(se.detection_sync, 0.0, 10.0), "selection.detection_sync", "in [0, 10] s"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(se.field_margin, 0.0, 50.0), "selection.field_margin", "in [0, 50] m"));
  INTENTNAV_RETURN_IF_ERROR(Require(se.trajectory_points >= 2 && se.trajectory_points <= 1000000,
                                    "selection.trajectory_points", "in [2, 1000000]"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(se.trajectory_spacing, 0.0, 10.0),
                                    "selection.trajectory_spacing", "in [0, 10] m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(se.timeout, 0.0, 3600.0), "selection.timeout", "in [0, 3600] s"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(se.sweep_timeout, 0.0, 3600.0), "selection.sweep_timeout", "in [0, 3600] s"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(se.recoveries >= 0 && se.recoveries <= 1000, "selection.recoveries", "in [0, 1000]"));
  INTENTNAV_RETURN_IF_ERROR(Require(se.fallback == "nearest" || se.fallback == "heading" ||
                                        se.fallback == "random" || se.fallback == "none",
                                    "selection.fallback", "nearest, heading, random or none"));
  return Status::Ok();
}

// Decision timing: the distances that trigger a decision or a STOP, and the period.
Status ValidateScheduler(const NavigatorOptions& o) {
  const auto& sc = o.scheduler;
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(sc.reach_distance, 0.0, 10.0), "scheduler.reach_distance", "in [0, 10] m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(sc.period, 0.01, 3600.0), "scheduler.period", "in [0.01, 3600] s"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(sc.stop_distance, 0.0, 10.0), "scheduler.stop_distance", "in [0, 10] m"));
  return Status::Ok();
}

// Target verification: thresholds and counts are ordered (detection <= acceptance, positives
// <= buffer frames).
Status ValidateTarget(const NavigatorOptions& o) {
  const auto& t = o.target;
  INTENTNAV_RETURN_IF_ERROR(Require(!t.categories.empty(), "target.categories", "non-empty"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(t.detection_threshold, 0.0, 1.0), "target.detection_threshold", "in [0, 1]"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(t.acceptance_threshold, t.detection_threshold, 1.0),
                                    "target.acceptance_threshold", "in [detection_threshold, 1]"));
  INTENTNAV_RETURN_IF_ERROR(Require(t.buffer_frames >= 1 && t.buffer_frames <= 100,
                                    "target.buffer_frames", "in [1, 100]"));
  INTENTNAV_RETURN_IF_ERROR(Require(t.min_positives >= 1 && t.min_positives <= t.buffer_frames,
                                    "target.min_positives", "in [1, buffer_frames]"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(t.voxel, 0.005, 1.0), "target.voxel", "in [0.005, 1] m"));
  INTENTNAV_RETURN_IF_ERROR(Require(t.min_component_voxels >= 1 && t.min_component_voxels <= 100000,
                                    "target.min_component_voxels", "in [1, 100000]"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(t.max_below_agent, 0.0, 10.0), "target.max_below_agent", "in [0, 10] m"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(t.step, 0.01, 1.0), "target.step", "in [0.01, 1] m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(t.max_shift, 0.0, 10.0), "target.max_shift", "in [0, 10] m"));
  for (const auto& [k, v] : t.category_max_shift) {
    INTENTNAV_RETURN_IF_ERROR(
        Require(Between(v, 0.0, 10.0), "target.category_max_shift", "in [0, 10] m per category"));
  }
  INTENTNAV_RETURN_IF_ERROR(
      Require(t.n_miss >= 1 && t.n_miss <= 1000, "target.n_miss", "in [1, 1000]"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(t.occlusion_margin, 0.0, 10.0), "target.occlusion_margin", "in [0, 10] m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(t.approach_distance, 0.0, 10.0), "target.approach_distance", "in [0, 10] m"));
  return Status::Ok();
}

// Planner inflation and the collision footprint, whose sizes must be positive.
Status ValidatePlanner(const NavigatorOptions& o) {
  const auto& pl = o.planner;
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(pl.robot_radius, 0.0, 2.0), "planner.robot_radius", "in [0, 2] m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(pl.snap_radius, 0.0, 5.0), "planner.snap_radius", "in [0, 5] m"));
  INTENTNAV_RETURN_IF_ERROR(Require(Between(pl.min_region_area, 0.0, 100.0),
                                    "planner.min_region_area", "in [0, 100] m^2"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(pl.clearance, 0.0, 2.0), "planner.clearance", "in [0, 2] m"));
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(pl.clearance_weight, 0.0, 100.0), "planner.clearance_weight", "in [0, 100]"));
  const auto& fp = o.footprint;
  for (double v : {fp.length, fp.width, fp.radius, fp.height}) {
    INTENTNAV_RETURN_IF_ERROR(
        Require(Between(v, 1e-3, 10.0), "planner.footprint", "sizes in [0.001, 10] m"));
  }
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(fp.margin, 0.0, 1.0), "planner.footprint.margin", "in [0, 1] m"));
  return Status::Ok();
}

// Visual-memory bounds cap the memory the stored frames can take.
Status ValidateMemory(const NavigatorOptions& o) {
  const auto& vm = o.memory;
  INTENTNAV_RETURN_IF_ERROR(
      Require(Between(vm.key_resolution, 0.05, 10.0), "memory.key_resolution", "in [0.05, 10] m"));
  INTENTNAV_RETURN_IF_ERROR(Require(vm.stored_width >= 16 && vm.stored_width <= 4096,
                                    "memory.stored_width", "in [16, 4096] px"));
  INTENTNAV_RETURN_IF_ERROR(Require(vm.jpeg_quality >= 1 && vm.jpeg_quality <= 100,
                                    "memory.jpeg_quality", "in [1, 100]"));
  INTENTNAV_RETURN_IF_ERROR(Require(vm.max_entries >= 1 && vm.max_entries <= 1000000,
                                    "memory.max_entries", "in [1, 1000000]"));
  INTENTNAV_RETURN_IF_ERROR(Require(vm.max_bytes >= 1024 && vm.max_bytes <= (std::size_t{1} << 32),
                                    "memory.max_bytes", "in [1 KiB, 4 GiB]"));
  return Status::Ok();
}

// Sensor mounts place every frame on the map: non-finite or far-off components are errors.
Status ValidateMounts(const NavigatorOptions& o) {
  for (const auto* mount : {&o.camera_mount, &o.lidar_mount}) {
    const char* key = mount == &o.camera_mount ? "camera.mount" : "lidar.mount";
    for (double v : {mount->x, mount->y, mount->z, mount->roll, mount->pitch, mount->yaw}) {
      INTENTNAV_RETURN_IF_ERROR(
          Require(Between(v, -100.0, 100.0), key, "finite, every component in [-100, 100]"));
    }
  }
  return Status::Ok();
}

}  // namespace

Status ValidateNavigatorOptions(const NavigatorOptions& o) {
  // Sections in a fixed order, so the first bad key named never depends on the others.
  INTENTNAV_RETURN_IF_ERROR(ValidateMap(o));
  INTENTNAV_RETURN_IF_ERROR(ValidateDepth(o));
  INTENTNAV_RETURN_IF_ERROR(ValidateLidar(o));
  INTENTNAV_RETURN_IF_ERROR(ValidateFrontier(o));
  INTENTNAV_RETURN_IF_ERROR(ValidatePoseHistory(o));
  INTENTNAV_RETURN_IF_ERROR(ValidateCamera(o));
  INTENTNAV_RETURN_IF_ERROR(ValidateSelection(o));
  INTENTNAV_RETURN_IF_ERROR(ValidateScheduler(o));
  INTENTNAV_RETURN_IF_ERROR(ValidateTarget(o));
  INTENTNAV_RETURN_IF_ERROR(ValidatePlanner(o));
  INTENTNAV_RETURN_IF_ERROR(ValidateMemory(o));
  return ValidateMounts(o);
}

Status ParseNavigatorOptions(const std::string& yaml_text, NavigatorOptions* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "options output is NULL");
  YAML::Node root;
  INTENTNAV_RETURN_IF_ERROR(LoadSingleDocument(yaml_text, &root));
  NavigatorOptions parsed = *out;
  INTENTNAV_RETURN_IF_ERROR(Parse(root, &parsed));
  INTENTNAV_RETURN_IF_ERROR(ValidateNavigatorOptions(parsed));
  *out = parsed;
  return Status::Ok();
}

Status LoadNavigatorOptionsFile(const std::string& path, NavigatorOptions* out) {
  std::string text;
  INTENTNAV_RETURN_IF_ERROR(ReadConfigFile(path, &text));
  return ParseNavigatorOptions(text, out);
}

}  // namespace intentnav::config
