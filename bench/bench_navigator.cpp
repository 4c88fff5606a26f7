// Decision-cycle benchmarks of the Navigator (one core). Budget (docs/performance.md): a decision
// cycle without the neural selector <= 5 ms. The apartment is mapped with a 12-step sweep
// from two places; each iteration then forces a decision and waits for the worker:
// candidate set + geodesic field + BEV render + prompt on the caller's thread, the baseline
// selector on the worker, and the hand-off between them.
// Run: taskset -c 1 build/bench/intentnav_bench_navigator --benchmark_repetitions=9
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "intentnav/runtime/navigator.h"
#include "intentnav/sim/world/box_scene.h"

namespace {

using namespace intentnav;

const map::PinholeIntrinsics kIntrinsics = map::IntrinsicsFromHfov(640, 480, 79.0 * M_PI / 180.0);

std::unique_ptr<runtime::Navigator> MappedNavigator(const std::string& selector, double* t) {
  runtime::NavigatorOptions o;
  o.selection.selector = selector;
  std::unique_ptr<runtime::Navigator> nav;
  if (!runtime::Navigator::Create(o, &nav).ok()) return nullptr;
  if (!nav->SetGoal("chair").ok()) return nullptr;
  static const sim::BoxScene scene = sim::MakeApartmentScene();
  std::vector<float> depth;
  std::vector<uint8_t> rgb(640 * 480 * 3, 128);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(-1.0, -1.0), Eigen::Vector2d(1.0, -1.0)}) {
    for (int k = 0; k < 12; ++k) {
      *t += 0.25;
      const Pose3 body = PoseFromXyzRpy(p.x(), p.y(), 0, 0, 0, k * M_PI / 6);
      const Pose3 cam = body * OpticalFrameOf(PoseFromXyzRpy(0, 0, 0.88, 0, 0, 0));
      scene.RenderDepth(cam, kIntrinsics, 640, 480, 10.0, &depth);
      (void)nav->PushPose(*t, body);
      runtime::DepthFrame f;
      f.stamp = *t;
      f.image = {depth.data(), 640, 480, 0, map::DepthEncoding::kFloat32Metres};
      f.intrinsics = kIntrinsics;
      (void)nav->PushDepth(f);
      runtime::RgbFrame r;
      r.stamp = *t;
      r.data = rgb.data();
      r.width = 640;
      r.height = 480;
      (void)nav->PushRgb(r);
      runtime::UpdateResult u;
      (void)nav->Update(*t, &u);
      (void)nav->WaitForDecision(1.0);
    }
  }
  return nav;
}

void BM_DecisionCycle(benchmark::State& state) {
  const char* selectors[] = {"random", "nearest", "heading"};
  const std::string selector = selectors[state.range(0)];
  double t = 0.0;
  std::unique_ptr<runtime::Navigator> nav = MappedNavigator(selector, &t);
  if (!nav) {
    state.SkipWithError("navigator setup failed");
    return;
  }
  nav->ResetLatency();
  runtime::UpdateResult u;
  for (auto _ : state) {
    (void)nav->RequestDecision(false);
    t += 0.01;
    (void)nav->Update(t, &u);
    (void)nav->WaitForDecision(1.0);
    (void)nav->Update(t, &u);
    benchmark::DoNotOptimize(u.decision);
  }
  const runtime::LatencyReport rep = nav->Latency();
  state.counters["candidates"] = u.candidates;
  state.counters["cycle_median_ms"] = rep[runtime::LatencyModule::kCycle].median_ms;
  state.counters["render_median_ms"] = rep[runtime::LatencyModule::kRender].median_ms;
  state.counters["select_median_ms"] = rep[runtime::LatencyModule::kSelection].median_ms;
  state.SetLabel(selector);
}
BENCHMARK(BM_DecisionCycle)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
