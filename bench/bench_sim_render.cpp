// Simulator rendering benchmark (one core). Budget (docs/performance.md): one RGB-D + semantic
// 640x480 frame <= 3 ms.
// Run: build/bench/intentnav_bench_sim_render --benchmark_repetitions=9
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "intentnav/sim/world/box_scene.h"
#include "intentnav/sim/world/house.h"
#include "intentnav/sim/world/house_appearance.h"
#include "intentnav/sim/world/scene_renderer.h"

namespace {

using namespace intentnav;

// Times one 640x480, 79 deg frame from a level camera 0.88 m above (x, y), looking along yaw.
void TimeFrames(benchmark::State& state, sim::SceneRenderer* renderer, double x, double y,
                double yaw) {
  const Pose3 cam = OpticalFrameOf(PoseFromXyzRpy(x, y, 0.88, 0, 0, yaw));
  const map::PinholeIntrinsics k = map::IntrinsicsFromHfov(640, 480, 79.0 * M_PI / 180.0);
  sim::RenderedFrame frame;
  for (auto _ : state) {
    renderer->Render(cam, k, 640, 480, sim::DepthClip{}, &frame);
    benchmark::DoNotOptimize(frame.depth.data());
  }
}

void BM_RenderRgbDepthSemantic(benchmark::State& state) {
  const sim::BoxScene scene = sim::MakeApartmentScene();
  std::vector<sim::BoxAppearance> look(scene.boxes().size());
  for (std::size_t i = 0; i < look.size(); ++i) {
    if (scene.boxes()[i].label != "wall") {
      look[i].instance_id = static_cast<int32_t>(i);
      look[i].category_id = 1;
      look[i].painted_by_room = false;
      look[i].material = {{150, 90, 60}, sim::Pattern::kPlanks, 0.12f};
    }
  }
  sim::RegionMap regions;
  regions.default_floor = {{170, 150, 120}, sim::Pattern::kTiles, 0.3f};
  sim::SceneRenderer renderer(scene, look, regions);
  TimeFrames(state, &renderer, -1.0, -1.0, 0.3);
}
BENCHMARK(BM_RenderRgbDepthSemantic)->Unit(benchmark::kMillisecond)->UseRealTime();

// A procedural val house (seed 100003), camera in its largest room looking across it.
void BM_RenderHouseFrame(benchmark::State& state) {
  const sim::House house = sim::GenerateHouse(100003);
  const sim::HouseAppearance look = sim::MakeHouseAppearance(house);
  sim::SceneRenderer renderer(house.scene, look.boxes, look.regions);
  TimeFrames(state, &renderer, 8.40, 7.60, -2.55);
  state.counters["boxes"] = static_cast<double>(house.scene.boxes().size());
}
BENCHMARK(BM_RenderHouseFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
