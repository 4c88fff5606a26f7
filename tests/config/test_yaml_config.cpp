#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "intentnav/config/yaml_config.h"

namespace intentnav::config {
namespace {

using runtime::NavigatorOptions;

StatusCode Parse(const std::string& text, NavigatorOptions* o = nullptr) {
  NavigatorOptions local;
  return ParseNavigatorOptions(text, o ? o : &local).code();
}

TEST(YamlConfig, EmptyTextKeepsThePaperDefaults) {
  NavigatorOptions o;
  ASSERT_EQ(Parse("", &o), StatusCode::kOk);
  EXPECT_DOUBLE_EQ(o.map.resolution, 0.05);
  EXPECT_EQ(o.map.local_window, 448);
  EXPECT_EQ(o.map.global_window, 1344);
  EXPECT_DOUBLE_EQ(o.depth.filter.min_range, 0.51);
  EXPECT_DOUBLE_EQ(o.depth.filter.max_range, 4.9);
  EXPECT_DOUBLE_EQ(o.depth.filter.completion_min_foreground, 0.58);
  EXPECT_DOUBLE_EQ(o.depth.filter.completion_min_jump, 0.08);
  EXPECT_DOUBLE_EQ(o.depth.near_field.bin_width, 3.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(o.depth.near_field.max_range, 2.0);
  EXPECT_DOUBLE_EQ(o.depth.bands.floor_band, 0.2);
  EXPECT_DOUBLE_EQ(o.depth.bands.obstacle_top, 1.5);
  EXPECT_DOUBLE_EQ(o.lidar.sector, 79.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(o.lidar.band_min, -0.4);
  EXPECT_DOUBLE_EQ(o.lidar.band_max, 1.2);
  EXPECT_DOUBLE_EQ(o.lidar.min_range, 0.1);
  EXPECT_DOUBLE_EQ(o.lidar.speckle_voxel, 0.10);
  EXPECT_EQ(o.lidar.speckle_min_points, 2);
  EXPECT_DOUBLE_EQ(o.frontier.min_robot_distance, 0.7);
  EXPECT_DOUBLE_EQ(o.frontier.merge_distance, 1.0);
  EXPECT_EQ(o.frontier.max_count, 32);
  EXPECT_DOUBLE_EQ(o.camera_mount.z, 0.88);
}

TEST(YamlConfig, ValuesAreRead) {
  NavigatorOptions o;
  ASSERT_EQ(Parse("map: {robot_radius: 0.25}\nfrontier:\n  window: local\n  min_cells: 5\n"
                  "camera:\n  mount: {z: 1.2, pitch: -0.1}\nlidar: {sector: 6.283185307179586}\n",
                  &o),
            StatusCode::kOk);
  EXPECT_DOUBLE_EQ(o.map.robot_radius, 0.25);
  EXPECT_EQ(o.frontier_window, runtime::MapWindow::kLocal);
  EXPECT_EQ(o.frontier.min_cells, 5);
  EXPECT_DOUBLE_EQ(o.camera_mount.z, 1.2);
  EXPECT_DOUBLE_EQ(o.camera_mount.pitch, -0.1);
  EXPECT_DOUBLE_EQ(o.lidar.sector, 2 * M_PI);
}

TEST(YamlConfig, ErrorsNameTheKey) {
  NavigatorOptions o;
  Status s = ParseNavigatorOptions("frontier:\n  min_cels: 5\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigUnknownKey);
  EXPECT_NE(s.message().find("frontier.min_cels"), std::string::npos) << s.message();
  s = ParseNavigatorOptions("camera:\n  mount: {zz: 1}\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigUnknownKey);
  EXPECT_NE(s.message().find("camera.mount.zz"), std::string::npos) << s.message();
  s = ParseNavigatorOptions("bogus: 1\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigUnknownKey);
  s = ParseNavigatorOptions("map:\n  resolution: fine\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue);
  EXPECT_NE(s.message().find("map.resolution"), std::string::npos) << s.message();
  s = ParseNavigatorOptions("frontier:\n  min_cells: 2.5\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue);
  s = ParseNavigatorOptions("depth:\n  max_range: 0.3\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue);
  EXPECT_NE(s.message().find("depth.max_range"), std::string::npos) << s.message();
  s = ParseNavigatorOptions("map:\n  resolution: .nan\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue);
  s = ParseNavigatorOptions("map:\n  local_window: 447\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue);
  s = ParseNavigatorOptions("frontier:\n  window: sideways\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue);
  s = ParseNavigatorOptions("map: [1, 2]\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue);
  s = ParseNavigatorOptions("map:\n  resolution: [0.05]\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue);
  s = ParseNavigatorOptions("pose_history: {capacity: -3}\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue);
  s = ParseNavigatorOptions("map: {resolution: 0.05\n", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigParse);
  s = ParseNavigatorOptions("just a string", &o);
  EXPECT_EQ(s.code(), StatusCode::kConfigInvalidValue);
}

TEST(YamlConfig, DecisionLoopSectionsAreRead) {
  NavigatorOptions o;
  ASSERT_EQ(Parse("selection: {selector: heading, seed: 7, sweep_angle: 0}\n"
                  "scheduler: {reach_distance: 0.6, period: 4.0, stop_distance: 0.3}\n"
                  "target: {categories: [chair, stool], aliases: {chair: [seat, armchair]},\n"
                  "         category_max_shift: {stool: 1.2}, n_miss: 7,\n"
                  "         detection_threshold: 0.25, acceptance_threshold: 0.5}\n"
                  "planner: {robot_radius: 0.3, footprint: {shape: box, length: 0.7, width: 0.5}}\n"
                  "memory: {stored_width: 160, max_entries: 64}\n"
                  "camera: {hfov: 1.5}\n",
                  &o),
            StatusCode::kOk);
  EXPECT_EQ(o.selection.selector, "heading");
  EXPECT_EQ(o.selection.seed, 7u);
  EXPECT_EQ(o.selection.sweep_angle, 0.0);
  EXPECT_DOUBLE_EQ(o.scheduler.period, 4.0);
  EXPECT_EQ(o.target.categories, (std::vector<std::string>{"chair", "stool"}));
  EXPECT_EQ(o.target.aliases.at("chair"), (std::vector<std::string>{"seat", "armchair"}));
  EXPECT_EQ(o.target.aliases.count("sofa"), 0u);  // the map is replaced, not merged
  EXPECT_DOUBLE_EQ(o.target.category_max_shift.at("stool"), 1.2);
  EXPECT_EQ(o.target.n_miss, 7);
  EXPECT_DOUBLE_EQ(o.planner.robot_radius, 0.3);
  EXPECT_EQ(o.footprint.shape, planning::FootprintShape::kBox);
  EXPECT_DOUBLE_EQ(o.footprint.length, 0.7);
  EXPECT_EQ(o.memory.stored_width, 160);
  EXPECT_DOUBLE_EQ(o.camera_hfov, 1.5);
}

TEST(YamlConfig, DecisionLoopErrorsNameTheKey) {
  auto message = [](const std::string& text) {
    NavigatorOptions o;
    return ParseNavigatorOptions(text, &o).message();
  };
  EXPECT_NE(message("selection: {selector: Greedy}").find("selection.selector"), std::string::npos);
  EXPECT_NE(message("target: {categories: chair}").find("target.categories"), std::string::npos);
  EXPECT_NE(message("target: {aliases: {chair: 3}}").find("target.aliases.chair"),
            std::string::npos);
  EXPECT_NE(message("target: {acceptance_threshold: 0.1}").find("target.acceptance_threshold"),
            std::string::npos);
  EXPECT_NE(message("planner: {footprint: {shape: blob}}").find("planner.footprint.shape"),
            std::string::npos);
  EXPECT_NE(message("planner: {footprint: {wheels: 4}}").find("planner.footprint.wheels"),
            std::string::npos);
  EXPECT_NE(message("scheduler: {period: 0}").find("scheduler.period"), std::string::npos);
  EXPECT_NE(message("memory: {jpeg_quality: 101}").find("memory.jpeg_quality"), std::string::npos);
}

TEST(YamlConfig, FailedParseLeavesTheOutputUntouched) {
  NavigatorOptions o;
  o.map.robot_radius = 0.3;
  EXPECT_NE(Parse("map: {robot_radius: 0.25, bogus: 1}\n", &o), StatusCode::kOk);
  EXPECT_DOUBLE_EQ(o.map.robot_radius, 0.3);
}

TEST(YamlConfig, MissingFileIsAnIoError) {
  NavigatorOptions o;
  EXPECT_EQ(LoadNavigatorOptionsFile("/nonexistent/intentnav.yaml", &o).code(), StatusCode::kIo);
}

TEST(YamlConfig, EveryShippedProfileLoads) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(INTENTNAV_CONFIG_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    NavigatorOptions o;
    const Status s = LoadNavigatorOptionsFile(entry.path().string(), &o);
    EXPECT_TRUE(s.ok()) << entry.path() << ": " << s.message();
    ++n;
  }
  EXPECT_GE(n, 4);
}

}  // namespace
}  // namespace intentnav::config
