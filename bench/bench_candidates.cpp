// Candidate-set benchmarks (one core). SetTrajectoryDistances runs once per decision and is
// a linear scan, trajectory points x candidates: this measures it from a short episode's
// trajectory (1,500 points) up to the navigator's cap (NavigatorOptions::trajectory_points,
// 20,000), at the largest candidate set (32).
// Run: taskset -c 1 build/bench/intentnav_bench_candidates --benchmark_repetitions=9
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <deque>
#include <vector>

#include "intentnav/candidates/candidate_set.h"
#include "intentnav/policy/prompt.h"

namespace {

using namespace intentnav;

void BM_TrajectoryDistances(benchmark::State& state) {
  // A walk of N points 5 cm apart, spiralling out from 0.5 m, and 32 candidates 8 m out.
  // The cost is N x 32 distance evaluations whatever the shape; the shape only keeps the
  // compiler from folding the scan.
  std::deque<Eigen::Vector2d> trajectory;
  for (int64_t i = 0; i < state.range(0); ++i) {
    const double s = 0.05 * static_cast<double>(i);
    const double r = 0.5 + 0.02 * std::sqrt(s);
    trajectory.emplace_back(r * std::cos(s / r), r * std::sin(s / r));
  }
  std::vector<candidates::Candidate> set(policy::kMaxCandidateIds);
  for (std::size_t k = 0; k < set.size(); ++k) {
    const double a = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(set.size());
    set[k].world = Eigen::Vector2d(8.0 * std::cos(a), 8.0 * std::sin(a));
  }
  for (auto _ : state) {
    candidates::SetTrajectoryDistances(trajectory, &set);
    benchmark::DoNotOptimize(set.data());
  }
  state.counters["points"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_TrajectoryDistances)
    ->Arg(1500)
    ->Arg(5000)
    ->Arg(20000)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
