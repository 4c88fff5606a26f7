// Mapping and frontier benchmarks (one core). Budgets (docs/performance.md): depth frame 640x480
// <= 2 ms, LiDAR scan of 30k points <= 2 ms, frontiers on 448^2 <= 1 ms, on 1344^2 <= 5 ms.
// Run: build/bench/intentnav_bench_mapping --benchmark_repetitions=9
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <vector>

#include "intentnav/frontier/frontier_extractor.h"
#include "intentnav/map/depth_integrator.h"
#include "intentnav/map/lidar_integrator.h"
#include "intentnav/render/bev_renderer.h"
#include "intentnav/sim/world/box_scene.h"
#include "map_scenes.h"

namespace {

using namespace intentnav;

using bench::Body;
using bench::Camera;
using bench::kIntrinsics;

const sim::BoxScene& Apartment() {
  static const sim::BoxScene scene = sim::MakeApartmentScene();
  return scene;
}

void BM_DepthFrame(benchmark::State& state) {
  const bool mm = state.range(0) == 1;
  const bench::DepthFrame frame = bench::MakeDepthFrame(Apartment());
  const Pose3& body = frame.body;
  const map::DepthImageView view = frame.View(mm);
  map::BevMap m;
  m.UpdateAgent(body);
  map::DepthIntegrator integrator;
  map::DepthIntegrationStats stats;
  for (auto _ : state) {
    const Status s = integrator.Integrate(view, kIntrinsics, Camera(body), body, &m, &stats);
    benchmark::DoNotOptimize(s.ok());
  }
  state.counters["valid_px"] = static_cast<double>(stats.valid_pixels);
  state.SetLabel(mm ? "uint16 mm" : "float32 m");
}
BENCHMARK(BM_DepthFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LidarScan(benchmark::State& state) {
  const bool full = state.range(0) == 1;
  const Pose3 body = Body(-1.0, -1.0, 0.3, 0.5);
  sim::LidarModel model;
  model.channels = 16;
  model.azimuth_steps = 1875;  // 16 x 1875 = 30 000 beams
  std::vector<float> points;
  Apartment().RenderLidar(body, model, &points);
  map::LidarIntegratorOptions o;
  if (full) o.sector = 2.0 * M_PI;
  map::LidarIntegrator integrator(o);
  map::BevMap m;
  m.UpdateAgent(body);
  map::LidarIntegrationStats stats;
  const map::LidarScanView view{points.data(), points.size() / 3, 3, map::PointFrame::kSensor};
  for (auto _ : state) {
    const Status s = integrator.Integrate(view, body, body, &m, &stats);
    benchmark::DoNotOptimize(s.ok());
  }
  state.counters["points"] = static_cast<double>(stats.input_points);
  state.counters["kept"] = static_cast<double>(stats.kept_points);
  state.SetLabel(full ? "360 deg" : "79 deg sector");
}
BENCHMARK(BM_LidarScan)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The apartment mapped by 12-step sweeps at six places, as after a few minutes of search.
const map::BevMap& MappedApartment() {
  static const map::BevMap mapped = bench::MapApartment(Apartment());
  return mapped;
}

void BM_Frontiers(benchmark::State& state) {
  const map::BevMap& m = MappedApartment();
  const map::CellRect window = state.range(0) == 448 ? m.LocalWindow() : m.GlobalWindow();
  frontier::FrontierExtractor fx;
  std::vector<frontier::Frontier> out;
  for (auto _ : state) {
    const Status s = fx.Extract(m, window, &out);
    benchmark::DoNotOptimize(s.ok());
  }
  state.counters["frontiers"] = static_cast<double>(out.size());
}
BENCHMARK(BM_Frontiers)->Arg(448)->Arg(1344)->Unit(benchmark::kMillisecond)->UseRealTime();

// Worst case: a 1344^2 window explored almost everywhere (a 60 m x 60 m open hall).
void BM_FrontiersFullyExplored1344(benchmark::State& state) {
  map::BevMap m;
  m.UpdateAgent(Body(0, 0, 0));
  bench::StampExploredHall(&m);
  frontier::FrontierExtractor fx;
  std::vector<frontier::Frontier> out;
  for (auto _ : state) {
    const Status s = fx.Extract(m, m.GlobalWindow(), &out);
    benchmark::DoNotOptimize(s.ok());
  }
}
BENCHMARK(BM_FrontiersFullyExplored1344)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

namespace {
void BM_DepthPreprocessOnly(benchmark::State& state) {
  const Pose3 body = Body(-1.0, -1.0, 0.3);
  std::vector<float> depth;
  Apartment().RenderDepth(Camera(body), kIntrinsics, 640, 480, 10.0, &depth);
  map::DepthPreprocessor p;
  std::vector<float> out;
  for (auto _ : state) {
    p.Run({depth.data(), 640, 480, 0, map::DepthEncoding::kFloat32Metres}, &out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_DepthPreprocessOnly)->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace
namespace {
// The 448^2 policy image of the mapped apartment (budget 0.5 ms).
void BM_BevRender448(benchmark::State& state) {
  const map::BevMap& m = MappedApartment();
  const map::CellRect w = m.LocalWindow();
  std::vector<uint8_t> flags(w.area());
  m.ReadFlags(w, flags.data(), w.cols);
  frontier::FrontierExtractor fx;
  std::vector<frontier::Frontier> found;
  (void)fx.Extract(m, w, &found);
  render::BevScene scene;
  scene.flags = flags.data();
  scene.agent = {224, 224};
  scene.agent_yaw = 0.3;
  for (const auto& f : found) {
    scene.frontiers.push_back(
        {static_cast<double>(f.cell.row - w.row0), static_cast<double>(f.cell.col - w.col0)});
  }
  for (int i = 0; i < 200; ++i) scene.trajectory.push_back({224.0 + 0.3 * i, 150.0 + 0.4 * i});
  scene.target = render::PixelPosition{200, 260};
  render::BevRenderer renderer;
  cv::Mat img;
  for (auto _ : state) {
    const Status s = renderer.Render(scene, &img);
    benchmark::DoNotOptimize(s.ok());
  }
}
BENCHMARK(BM_BevRender448)->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace

BENCHMARK_MAIN();
