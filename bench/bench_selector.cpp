// Latency of the learned selector's Select (libtorch builds only), one thread, at 1, 8, 16
// and 32 candidates:
//   Warm  every candidate's frame embedding is cached (the deployed steady state: a frame is
//         encoded once, at birth): BEV preprocessing + selector_head + softmax.
//   Cold  every candidate brings a new frame: the same plus ego preprocessing and one batched
//         ego_encoder call over all N images.
// The model: $INTENTNAV_MODEL_DIR, else the default model directory when it holds a model,
// else the analytic reference model the tests generate (ctest -R learned_reference_model).
// Run: taskset -c 1 build-torch/bench/intentnav_bench_selector --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "intentnav/learned/learned_selector.h"

namespace {

using namespace intentnav;

bool HasModel(const std::string& dir) {
  struct stat st {};
  return ::stat((dir + "/model.json").c_str(), &st) == 0;
}

std::string ModelDir() {
  const char* env = std::getenv("INTENTNAV_MODEL_DIR");
  if (env != nullptr && env[0] != '\0') return env;
  const std::string def = policy::DefaultModelDir();
  if (HasModel(def)) return def;
  return INTENTNAV_REFERENCE_MODEL_DIR;
}

policy::LearnedSelector* Selector() {
  static std::unique_ptr<policy::LearnedSelector> s = [] {
    const std::string dir = ModelDir();
    std::unique_ptr<policy::LearnedSelector> out;
    policy::LearnedSelectorOptions o;
    o.threads = 1;
    const Status st = policy::LearnedSelector::Load(dir, o, &out);
    if (!st.ok()) {
      std::fprintf(stderr,
                   "cannot load the model in %s: %s\n(run ctest -R learned_reference_model "
                   "or set INTENTNAV_MODEL_DIR)\n",
                   dir.c_str(), st.message().c_str());
      std::exit(1);
    }
    std::fprintf(stderr, "bench_selector: model %s (embed_dim %d)\n", dir.c_str(),
                 out->embed_dim());
    return out;
  }();
  return s.get();
}

policy::SelectorInput Input(int n) {
  policy::SelectorInput in;
  in.goal = "chair";
  in.agent_yaw = 0.4;
  in.bev = cv::Mat(448, 448, CV_8UC3);
  cv::randu(in.bev, 0, 255);
  for (int i = 0; i < n; ++i) {
    policy::SelectorCandidate c;
    const double rel = 0.2 * i - 3.0;
    c.feature = {0.05 + 0.02 * i, std::sin(rel), std::cos(rel)};
    c.world = Eigen::Vector2d(1.0 + i, 0.5 * i);
    in.candidates.push_back(c);
  }
  in.images.resize(static_cast<std::size_t>(n));
  in.image_ids.assign(static_cast<std::size_t>(n), 0);
  return in;
}

std::vector<cv::Mat> Frames(int n) {
  std::vector<cv::Mat> f;
  for (int i = 0; i < n; ++i) {
    f.emplace_back(480, 640, CV_8UC3);
    cv::randu(f.back(), 0, 255);
  }
  return f;
}

void BM_SelectWarm(benchmark::State& state) {
  policy::LearnedSelector* s = Selector();
  const int n = static_cast<int>(state.range(0));
  policy::SelectorInput in = Input(n);
  in.images = Frames(n);
  for (int i = 0; i < n; ++i) in.image_ids[static_cast<std::size_t>(i)] = 1 + i;
  std::vector<double> p;
  if (!s->Select(in, &p).ok()) state.SkipWithError("Select failed");
  in.images.assign(static_cast<std::size_t>(n), cv::Mat());  // cached: not decoded
  s->ResetCounters();
  for (auto _ : state) {
    if (!s->Select(in, &p).ok()) state.SkipWithError("Select failed");
    benchmark::DoNotOptimize(p.data());
  }
  if (s->counters().encodes != 0) state.SkipWithError("warm case encoded frames");
  s->ClearCache();
}

void BM_SelectCold(benchmark::State& state) {
  policy::LearnedSelector* s = Selector();
  const int n = static_cast<int>(state.range(0));
  policy::SelectorInput in = Input(n);
  in.images = Frames(n);
  uint64_t next_id = 1000000;
  std::vector<double> p;
  s->ResetCounters();
  for (auto _ : state) {
    for (int i = 0; i < n; ++i) in.image_ids[static_cast<std::size_t>(i)] = next_id++;
    if (!s->Select(in, &p).ok()) state.SkipWithError("Select failed");
    benchmark::DoNotOptimize(p.data());
  }
  if (s->counters().encoder_calls != s->counters().selects)
    state.SkipWithError("cold case: one encoder call per Select expected");
  s->ClearCache();
}

BENCHMARK(BM_SelectWarm)->Arg(1)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SelectCold)->Arg(1)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
