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
#include "map_scenes.h"

namespace {

using namespace intentnav;

using bench::Body;
using bench::Camera;
using bench::kIntrinsics;

// BM_DepthFrame: one frame integrated `n` times into the same map.
void Depth(bool mm, int n) {
  const sim::BoxScene scene = sim::MakeApartmentScene();
  const bench::DepthFrame frame = bench::MakeDepthFrame(scene);
  const Pose3& body = frame.body;
  const map::DepthImageView view = frame.View(mm);
  map::BevMap m;
  m.UpdateAgent(body);
  map::DepthIntegrator integrator;
  for (int i = 0; i < n; ++i) (void)integrator.Integrate(view, kIntrinsics, Camera(body), body, &m);
}

// BM_Frontiers/448: the apartment mapped by 12-step sweeps at six places.
void Frontiers448(int n) {
  const map::BevMap m = bench::MapApartment(sim::MakeApartmentScene());
  frontier::FrontierExtractor fx;
  std::vector<frontier::Frontier> out;
  for (int i = 0; i < n; ++i) (void)fx.Extract(m, m.LocalWindow(), &out);
}

// BM_FrontiersFullyExplored1344.
void Hall(int n) {
  map::BevMap m;
  m.UpdateAgent(Body(0, 0, 0));
  bench::StampExploredHall(&m);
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
