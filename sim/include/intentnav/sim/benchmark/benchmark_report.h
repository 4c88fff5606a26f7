// Reporting a closed-loop benchmark: the results table (SR, SPL, SoftSPL in %, DTG in m,
// ECR, LSR, PMR, RRR and the commit rate in %, means over episodes as Aggregate defines
// them), the per-module latency table (paper table 9: mean +- std, median, count), the
// progress line, and results.json.
#pragma once

#include <string>

#include "intentnav/core/status.h"
#include "intentnav/sim/benchmark/benchmark.h"

namespace intentnav::sim {

std::string FormatResultsTable(const BenchmarkResult& result);
std::string FormatLatencyTable(const BenchmarkResult& result);
// How the episodes ended (the failure taxonomy, sim/episode_outcome.h): every end with its
// share of all episodes, the details indented under their end, then one row per goal
// category with its SR and the share of each failure.
std::string FormatFailureTable(const FailureTable& table);

// "[#####.....] 12/20 episodes  SR 58.3%  elapsed 0:42  ETA 0:28" (no newline).
std::string FormatProgressLine(const BenchmarkProgress& progress, int bar_width = 30);

// results.json: the request (when given), the aggregate, the latency tables and every
// episode's metrics (undefined ratios and infinite distances are null). Units: SR / SPL /
// SoftSPL in % in the aggregate, fractions per episode; ratios as fractions; m; ms.
Status WriteBenchmarkJson(const BenchmarkResult& result, const BenchmarkRequest* request,
                          const std::string& path);

}  // namespace intentnav::sim
