// Fixed-iteration driver of the mapping benchmarks' scenes for instruction-count profiles
// (valgrind --tool=callgrind): unlike Google Benchmark it runs the same number of
// iterations on every run, so instruction counts compare exactly between builds.
// Run: valgrind --tool=callgrind build/bench/intentnav_map_profile_driver depth 20
//      (scenes: depth, depth_mm, frontiers448, hall)
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "intentnav/frontier/frontier_extractor.h"
#include "intentnav/map/depth_integrator.h"
#include "intentnav/sim/world/box_scene.h"

namespace {

using namespace intentnav;

const map::PinholeIntrinsics kIntrinsics = map::IntrinsicsFromHfov(640, 480, 79.0 * M_PI / 180.0);

Pose3 Body(double x, double y, double yaw) { return PoseFromXyzRpy(x, y, 0, 0, 0, yaw); }
Pose3 Camera(const Pose3& body) {
  return body * OpticalFrameOf(PoseFromXyzRpy(0, 0, 0.88, 0, 0, 0));
}

// BM_DepthFrame: one frame integrated `n` times into the same map.
void Depth(bool mm, int n) {
  const sim::BoxScene scene = sim::MakeApartmentScene();
  const Pose3 body = Body(-1.0, -1.0, 0.3);
  std::vector<float> depth;
  scene.RenderDepth(Camera(body), kIntrinsics, 640, 480, 10.0, &depth);
  std::vector<uint16_t> depth_mm(depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i)
    depth_mm[i] = static_cast<uint16_t>(depth[i] * 1000.0f);
  const map::DepthImageView view =
      mm ? map::DepthImageView{depth_mm.data(), 640, 480, 0, map::DepthEncoding::kUint16Millimetres}
         : map::DepthImageView{depth.data(), 640, 480, 0, map::DepthEncoding::kFloat32Metres};
  map::BevMap m;
  m.UpdateAgent(body);
  map::DepthIntegrator integrator;
  for (int i = 0; i < n; ++i) (void)integrator.Integrate(view, kIntrinsics, Camera(body), body, &m);
}

// BM_Frontiers/448: the apartment mapped by 12-step sweeps at six places.
void Frontiers448(int n) {
  const sim::BoxScene scene = sim::MakeApartmentScene();
  map::BevMap m;
  map::DepthIntegrator integrator;
  std::vector<float> depth;
  const double stops[][2] = {{-2.0, -1.0}, {1.0, -2.0}, {0.5, 2.0},
                             {4.5, -1.5},  {8.0, -1.0}, {-1.0, 3.5}};
  for (const auto& p : stops) {
    for (int k = 0; k < 12; ++k) {
      const Pose3 body = Body(p[0], p[1], k * M_PI / 6);
      m.UpdateAgent(body);
      scene.RenderDepth(Camera(body), kIntrinsics, 640, 480, 10.0, &depth);
      (void)integrator.Integrate({depth.data(), 640, 480, 0, map::DepthEncoding::kFloat32Metres},
                                 kIntrinsics, Camera(body), body, &m);
    }
  }
  m.UpdateAgent(Body(0.5, 2.0, 0.0));
  frontier::FrontierExtractor fx;
  std::vector<frontier::Frontier> out;
  for (int i = 0; i < n; ++i) (void)fx.Extract(m, m.LocalWindow(), &out);
}

// BM_FrontiersFullyExplored1344.
void Hall(int n) {
  map::BevMap m;
  m.UpdateAgent(Body(0, 0, 0));
  std::vector<uint8_t> block(1200 * 1200, map::kExplored);
  for (int i = 0; i < 1200; ++i) {
    block[i] = block[1199 * 1200 + i] = block[i * 1200] = map::kExplored | map::kOccupied;
  }
  for (int i = 0; i < 1200; i += 37) block[600 * 1200 + i] = map::kExplored | map::kOccupied;
  block[600] = 0;
  m.grid().MergeOr({-600, -600, 1200, 1200}, block.data(), 1200);
  frontier::FrontierExtractor fx;
  std::vector<frontier::Frontier> out;
  for (int i = 0; i < n; ++i) (void)fx.Extract(m, m.GlobalWindow(), &out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s depth|depth_mm|frontiers448|hall iterations\n", argv[0]);
    return 2;
  }
  const int n = std::atoi(argv[2]);
  if (!std::strcmp(argv[1], "depth")) {
    Depth(false, n);
  } else if (!std::strcmp(argv[1], "depth_mm")) {
    Depth(true, n);
  } else if (!std::strcmp(argv[1], "frontiers448")) {
    Frontiers448(n);
  } else if (!std::strcmp(argv[1], "hall")) {
    Hall(n);
  } else {
    return 2;
  }
  return 0;
}
