// intentnav-sim render: RGB, depth and semantic frames of a house with simulated detections.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.h"
#include "intentnav/sim/episodes/agent.h"
#include "intentnav/sim/episodes/world_grid.h"
#include "intentnav/sim/world/house.h"
#include "intentnav/sim/world/house_appearance.h"
#include "intentnav/sim/world/scene_renderer.h"
#include "intentnav/sim/world/sensor_noise.h"
#include "intentnav/sim/world/simulated_detector.h"

namespace intentnav::sim::tools {

namespace {

// A pose in the middle of the largest room, on a navigable cell, looking at the house centre.
AgentState DefaultViewpoint(const House& house, const WorldGrid& grid) {
  std::size_t best = 0;
  for (std::size_t r = 1; r < house.rooms.size(); ++r) {
    if (house.rooms[r].area > house.rooms[best].area) best = r;
  }
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const GridCell& cell : house.rooms[best].cells) {
    c += Eigen::Vector2d((cell.i + 0.5) * house.cell_size, (cell.j + 0.5) * house.cell_size);
  }
  c /= std::max<std::size_t>(1, house.rooms[best].cells.size());
  Eigen::Vector2d p = c;
  for (double r = 0.0; r < 3.0 && !grid.Navigable(p.x(), p.y()); r += 0.05) {
    for (int k = 0; k < 16 && !grid.Navigable(p.x(), p.y()); ++k)
      p = c + r * Eigen::Vector2d(std::cos(k * M_PI / 8), std::sin(k * M_PI / 8));
  }
  const Eigen::Vector2d centre = 0.5 * (house.bounds_min + house.bounds_max);
  const Eigen::Vector2d d = centre - p;
  return AgentState{p, d.norm() > 0.5 ? std::atan2(d.y(), d.x()) : 0.0};
}

}  // namespace

int RenderCommand(uint32_t seed, const std::string& prefix, double x, double y, double yaw,
                  bool noise) {
  const House house = GenerateHouse(seed);
  WorldGrid grid;
  if (const Status s =
          BuildWorldGrid(house.scene, house.bounds_min, house.bounds_max, AgentBody{}, &grid);
      !s.ok())
    return Fail(s);
  AgentState at = DefaultViewpoint(house, grid);
  if (std::isfinite(x) && std::isfinite(y)) at.position = Eigen::Vector2d(x, y);
  if (std::isfinite(yaw)) at.yaw = yaw;
  const HouseAppearance look = MakeHouseAppearance(house);
  SceneRenderer renderer(house.scene, look.boxes, look.regions);
  const Pose3 cam =
      OpticalFrameOf(PoseFromXyzRpy(at.position.x(), at.position.y(), 0.88, 0, 0, at.yaw));
  const map::PinholeIntrinsics k = map::IntrinsicsFromHfov(640, 480, 79.0 * M_PI / 180.0);
  RenderedFrame f;
  renderer.Render(cam, k, 640, 480, DepthClip{}, &f);
  std::mt19937 rng(seed);
  if (noise) {
    DepthNoiseOptions o;
    o.enabled = true;
    ApplyDepthNoise(o, &rng, &f);
  }
  const std::vector<Detection> dets =
      SimulateDetections(f, HouseObjectCategories(), 0.0, DetectorOptions{}, &rng);

  cv::Mat rgb(480, 640, CV_8UC3, f.rgb.data()), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::Mat depth8(480, 640, CV_8UC1), depth_color;
  for (int i = 0; i < 640 * 480; ++i)
    depth8.data[i] = static_cast<uint8_t>(std::min(255.0f, f.depth[i] / 5.0f * 255.0f));
  cv::applyColorMap(depth8, depth_color, cv::COLORMAP_TURBO);
  cv::Mat semantic(480, 640, CV_8UC3);
  for (int i = 0; i < 640 * 480; ++i) {
    const uint32_t id = static_cast<uint32_t>(f.instance[i]);
    const uint32_t h = id == 0 ? 0 : (id * 2654435761u);
    semantic.at<cv::Vec3b>(i / 640, i % 640) =
        id == 0 ? cv::Vec3b(40, 40, 40)
                : cv::Vec3b(64 + (h & 191), 64 + ((h >> 8) & 191), 64 + ((h >> 16) & 191));
  }
  cv::Mat boxes = bgr.clone();
  for (const Detection& d : dets) {
    cv::rectangle(boxes, cv::Rect(d.x0, d.y0, d.x1 - d.x0, d.y1 - d.y0), cv::Scalar(0, 255, 255),
                  1);
    char text[96];
    std::snprintf(text, sizeof text, "%s %.2f", d.label.c_str(), d.confidence);
    cv::putText(boxes, text, cv::Point(d.x0 + 2, std::max(10, d.y0 + 12)), cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(0, 255, 255), 1);
  }
  cv::Mat triplet;
  cv::hconcat(std::vector<cv::Mat>{boxes, depth_color, semantic}, triplet);
  const std::string files[] = {prefix + "_rgb.png", prefix + "_depth.png", prefix + "_semantic.png",
                               prefix + "_triplet.png"};
  const cv::Mat* images[] = {&bgr, &depth_color, &semantic, &triplet};
  for (int i = 0; i < 4; ++i) {
    if (!cv::imwrite(files[i], *images[i]))
      return Fail(Status(StatusCode::kIo, "cannot write " + files[i]));
  }
  std::printf("house %u, camera at (%.2f, %.2f) yaw %.2f rad, %zu detections\n", seed,
              at.position.x(), at.position.y(), at.yaw, dets.size());
  for (const Detection& d : dets)
    std::printf("  %-16s %.2f  box [%d %d %d %d]  depth %.2f m\n", d.label.c_str(), d.confidence,
                d.x0, d.y0, d.x1, d.y1, d.depth);
  std::printf("wrote %s (RGB with detections | depth | instances)\n", files[3].c_str());
  return 0;
}

}  // namespace intentnav::sim::tools
