// Maps the built-in apartment scene through the public C API, the way a vendor integration
// would: push poses and depth (or LiDAR) frames, read the map layers and frontiers back, and
// write them as PNG images. The smallest client that builds a whole map (the main job is now
// the closed-loop benchmark, intentnav-sim bench).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "intentnav/intentnav.h"
#include "intentnav/sim/world/box_scene.h"

namespace {

using intentnav::Pose3;

#define CHECK_OK(call)                                                               \
  do {                                                                               \
    const intentnav_status _s = (call);                                              \
    if (_s != INTENTNAV_OK) {                                                        \
      std::fprintf(stderr, "%s failed: %s (%s)\n", #call, intentnav_status_name(_s), \
                   intentnav_last_error(nav));                                       \
      return 1;                                                                      \
    }                                                                                \
  } while (0)

intentnav_pose ToCPose(double stamp, const Pose3& p) {
  intentnav_pose out{};
  out.struct_size = sizeof(out);
  out.stamp = stamp;
  const Eigen::Quaterniond q(p.linear());
  for (int i = 0; i < 3; ++i) out.position[i] = p.translation()[i];
  out.orientation[0] = q.w();
  out.orientation[1] = q.x();
  out.orientation[2] = q.y();
  out.orientation[3] = q.z();
  return out;
}

// The tour: 12-step panoramic sweeps (30 deg turns, as the paper's episode start) at each
// stop, 0.25 m forward moves between stops (Habitat's MOVE_FORWARD).
std::vector<Pose3> Tour() {
  const double stops[][2] = {{-1.5, -1.5}, {0.5, -1.0}, {0.5, 2.0}, {3.8, 2.0},
                             {4.6, -0.5},  {4.8, 3.5},  {7.5, 0.5}, {8.5, -2.5}};
  std::vector<Pose3> poses;
  double yaw = 0.0;
  Eigen::Vector2d at(stops[0][0], stops[0][1]);
  for (const auto& s : stops) {
    const Eigen::Vector2d to(s[0], s[1]);
    const Eigen::Vector2d d = to - at;
    if (d.norm() > 1e-6) {
      yaw = std::atan2(d.y(), d.x());
      const int steps = static_cast<int>(std::ceil(d.norm() / 0.25));
      for (int i = 1; i <= steps; ++i) {
        const Eigen::Vector2d p = at + d * (static_cast<double>(i) / steps);
        poses.push_back(intentnav::PoseFromXyzRpy(p.x(), p.y(), 0, 0, 0, yaw));
      }
    }
    at = to;
    for (int k = 1; k <= 12; ++k)
      poses.push_back(intentnav::PoseFromXyzRpy(at.x(), at.y(), 0, 0, 0, yaw + k * M_PI / 6));
  }
  return poses;
}

// Free white, occupied black, unexplored gray, trajectory blue, frontier cells green with a
// dark-green dot at each representative point, agent red arrow (the paper's BEV colours).
cv::Mat Render(const intentnav_navigator* nav, int32_t window, const intentnav_window_info& info,
               const std::vector<intentnav_frontier>& frontiers,
               const std::vector<std::vector<int32_t>>& cells, double yaw) {
  const int w = info.width, h = info.height;
  std::vector<uint8_t> occ(w * h), exp(w * h), traj(w * h), foot(w * h);
  intentnav_navigator_read_layer(nav, window, INTENTNAV_LAYER_OCCUPANCY, occ.data(), occ.size(), 0);
  intentnav_navigator_read_layer(nav, window, INTENTNAV_LAYER_EXPLORED, exp.data(), exp.size(), 0);
  intentnav_navigator_read_layer(nav, window, INTENTNAV_LAYER_TRAJECTORY, traj.data(), traj.size(),
                                 0);
  intentnav_navigator_read_layer(nav, window, INTENTNAV_LAYER_FOOTPRINT, foot.data(), foot.size(),
                                 0);
  cv::Mat img(h, w, CV_8UC3);
  for (int i = 0; i < w * h; ++i) {
    cv::Vec3b c(128, 128, 128);
    if (exp[i]) c = cv::Vec3b(255, 255, 255);
    if (traj[i]) c = cv::Vec3b(235, 170, 90);
    if (occ[i]) c = cv::Vec3b(0, 0, 0);
    img.at<cv::Vec3b>(i / w, i % w) = c;
  }
  for (std::size_t f = 0; f < frontiers.size(); ++f) {
    for (std::size_t j = 0; j + 1 < cells[f].size(); j += 2) {
      const int r = cells[f][j] - info.row0, c = cells[f][j + 1] - info.col0;
      if (r >= 0 && c >= 0 && r < h && c < w) img.at<cv::Vec3b>(r, c) = cv::Vec3b(0, 200, 0);
    }
  }
  for (const auto& f : frontiers) {
    cv::circle(img, cv::Point(f.col - info.col0, f.row - info.row0), 4, cv::Scalar(0, 120, 0),
               cv::FILLED);
  }
  const cv::Point agent(info.agent_col, info.agent_row);
  const cv::Point tip(agent.x + static_cast<int>(12 * std::cos(yaw)),
                      agent.y - static_cast<int>(12 * std::sin(yaw)));
  cv::arrowedLine(img, agent, tip, cv::Scalar(0, 0, 255), 2, cv::LINE_AA, 0, 0.4);
  return img;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Map the built-in apartment through the IntentNav C API and write PNGs"};
  std::string out_dir = "out";
  std::string config_path;
  bool lidar = false;
  app.add_option("--out", out_dir, "output folder for the images");
  app.add_option("--config", config_path, "YAML profile (default: the paper's defaults)");
  app.add_flag("--lidar", lidar, "map with a simulated 16-beam LiDAR instead of RGB-D depth");
  CLI11_PARSE(app, argc, argv);

  intentnav_navigator* nav = nullptr;
  const std::string yaml = lidar ? "lidar: {sector: 6.283185307179586}\n" : "";
  const intentnav_status created =
      config_path.empty()
          ? intentnav_navigator_create(yaml.c_str(), INTENTNAV_API_VERSION, &nav)
          : intentnav_navigator_create_from_file(config_path.c_str(), INTENTNAV_API_VERSION, &nav);
  if (created != INTENTNAV_OK) {
    std::fprintf(stderr, "create failed: %s\n", intentnav_last_error(nullptr));
    return 1;
  }
  std::filesystem::create_directories(out_dir);

  const intentnav::sim::BoxScene scene = intentnav::sim::MakeApartmentScene();
  const std::vector<Pose3> tour = Tour();
  const int width = 640, height = 480;
  const double hfov = 79.0 * M_PI / 180.0;
  const intentnav::map::PinholeIntrinsics k =
      intentnav::map::IntrinsicsFromHfov(width, height, hfov);
  const Pose3 mount = intentnav::OpticalFrameOf(intentnav::PoseFromXyzRpy(0, 0, 0.88, 0, 0, 0));
  const Pose3 lidar_body_offset = intentnav::PoseFromXyzRpy(0, 0, 0.5, 0, 0, 0);

  std::printf("IntentNav %s: mapping the apartment (%zu boxes) along %zu poses with %s\n",
              intentnav_version_string(), scene.boxes().size(), tour.size(),
              lidar ? "a 16-beam LiDAR" : "640x480 RGB-D depth");
  std::vector<float> depth, points;
  std::vector<double> integrate_ms;
  for (std::size_t i = 0; i < tour.size(); ++i) {
    const double stamp = 0.1 * static_cast<double>(i);
    // LiDAR robots report the body pose at the sensor (0.5 m up), as the CMU stack does.
    const Pose3 body = lidar ? tour[i] * lidar_body_offset : tour[i];
    const intentnav_pose pose = ToCPose(stamp, body);
    CHECK_OK(intentnav_navigator_push_pose(nav, &pose));
    if (lidar) {
      intentnav::sim::LidarModel model;
      scene.RenderLidar(body, model, &points);
      intentnav_lidar_scan scan{};
      scan.struct_size = sizeof(scan);
      scan.stamp = stamp;
      scan.points = points.data();
      scan.count = points.size() / 3;
      scan.frame = INTENTNAV_POINTS_SENSOR;
      const auto t1 = std::chrono::steady_clock::now();
      CHECK_OK(intentnav_navigator_push_lidar(nav, &scan));
      integrate_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count());
    } else {
      scene.RenderDepth(body * mount, k, width, height, 10.0, &depth);
      intentnav_depth_frame f{};
      f.struct_size = sizeof(f);
      f.stamp = stamp;
      f.data = depth.data();
      f.width = width;
      f.height = height;
      f.encoding = INTENTNAV_DEPTH_FLOAT32_M;
      f.fx = k.fx;
      f.fy = k.fy;
      f.cx = k.cx;
      f.cy = k.cy;
      const auto t1 = std::chrono::steady_clock::now();
      CHECK_OK(intentnav_navigator_push_depth(nav, &f));
      integrate_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count());
    }
    if ((i + 1) % 25 == 0 || i + 1 == tour.size()) {
      std::printf("  [%3zu%%] frame %zu / %zu\n", 100 * (i + 1) / tour.size(), i + 1, tour.size());
      std::fflush(stdout);
    }
  }
  const auto f0 = std::chrono::steady_clock::now();
  size_t count = 0;
  CHECK_OK(intentnav_navigator_update_frontiers(nav, &count));
  const double frontier_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - f0).count();
  std::vector<intentnav_frontier> frontiers(count);
  if (count > 0) {
    frontiers[0].struct_size = sizeof(intentnav_frontier);
    CHECK_OK(intentnav_navigator_get_frontiers(nav, frontiers.data(), frontiers.size(), &count));
  }
  std::vector<std::vector<int32_t>> cells(count);
  for (size_t i = 0; i < count; ++i) {
    size_t n = 0;
    CHECK_OK(intentnav_navigator_get_frontier_cells(nav, i, nullptr, 0, &n));
    cells[i].resize(2 * n);
    CHECK_OK(intentnav_navigator_get_frontier_cells(nav, i, cells[i].data(), n, &n));
  }

  intentnav_window_info global{}, local{};
  global.struct_size = local.struct_size = sizeof(intentnav_window_info);
  CHECK_OK(intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_GLOBAL, &global));
  CHECK_OK(intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_LOCAL, &local));
  std::vector<uint8_t> occ(static_cast<size_t>(global.width) * global.height), exp(occ.size());
  CHECK_OK(intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_GLOBAL, INTENTNAV_LAYER_OCCUPANCY,
                                          occ.data(), occ.size(), 0));
  CHECK_OK(intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_GLOBAL, INTENTNAV_LAYER_EXPLORED,
                                          exp.data(), exp.size(), 0));
  size_t n_occ = 0, n_exp = 0;
  for (size_t i = 0; i < occ.size(); ++i) {
    n_occ += occ[i] != 0;
    n_exp += exp[i] != 0;
  }
  intentnav_map_stats stats{};
  stats.struct_size = sizeof(stats);
  CHECK_OK(intentnav_navigator_get_map_stats(nav, &stats));

  const double yaw = intentnav::YawOf(tour.back());
  const cv::Mat global_img = Render(nav, INTENTNAV_WINDOW_GLOBAL, global, frontiers, cells, yaw);
  // Crop the global image to the explored part for viewing; the full window is also saved.
  const cv::Mat local_img = Render(nav, INTENTNAV_WINDOW_LOCAL, local, frontiers, cells, yaw);
  const std::string g = out_dir + "/map_global_1344.png", l = out_dir + "/map_local_448.png";
  cv::imwrite(g, global_img);
  cv::imwrite(l, local_img);
  // Overview: the explored part of the global window with a 1 m margin, scaled 3x.
  cv::Mat explored_mask(global.height, global.width, CV_8UC1, exp.data());
  const cv::Rect box = (cv::boundingRect(explored_mask) + cv::Size(40, 40) - cv::Point(20, 20)) &
                       cv::Rect(0, 0, global.width, global.height);
  cv::Mat overview;
  cv::resize(global_img(box), overview, cv::Size(), 3.0, 3.0, cv::INTER_NEAREST);
  const std::string o = out_dir + "/map_overview.png";
  cv::imwrite(o, overview);

  const double res = global.resolution;
  std::printf("\nResults\n");
  std::printf("  explored area        %8.1f m^2 (%zu cells)\n", n_exp * res * res, n_exp);
  std::printf("  occupied cells       %8zu\n", n_occ);
  std::printf("  map memory           %8.1f KiB in %llu tiles\n", stats.memory_bytes / 1024.0,
              static_cast<unsigned long long>(stats.tiles));
  std::printf("  %s integration  median %.2f ms over %zu frames (through the C API)\n",
              lidar ? "LiDAR" : "depth", Median(integrate_ms), integrate_ms.size());
  std::printf("  frontier extraction  %8.2f ms (global 1344^2 window)\n", frontier_ms);
  std::printf("  frontiers            %8zu\n", count);
  for (size_t i = 0; i < count; ++i) {
    std::printf("    #%zu  (%6.2f, %6.2f) m  %4u cells\n", i, frontiers[i].x, frontiers[i].y,
                frontiers[i].size_cells);
  }
  std::printf("  wrote %s, %s and %s\n", o.c_str(), g.c_str(), l.c_str());
  intentnav_navigator_destroy(nav);
  return 0;
}
