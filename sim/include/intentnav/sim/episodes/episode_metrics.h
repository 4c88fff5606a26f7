// Episode metrics for ObjectNav trajectories (reference/objectnav-conventions.md and paper
// appendix H): Success, SPL, SoftSPL, DTG, ECR, LSR, PMR, RRR and the target commit rate,
// plus their aggregate over episodes. Works on any trajectory (sim, demos, real robots).
//
// Trajectory convention (Habitat-Web reference_replay): steps[i] is the agent state after
// steps[i].action; steps[0] is the start state and its action is ignored (a dummy STOP in
// Habitat-Web). The episode called STOP iff it has >= 2 steps and the last action is kStop.
// "Step i" below is the transition from steps[i-1] to steps[i], i >= 1.
//
// Exact definitions where the paper is loose (N = steps.size(), p_i = (x_i, y_i)):
// - Success: STOP called and the Euclidean distance from p_{N-1} to the nearest goal view
//   point (the list passed in) is <= success_distance (0.1 m). Geodesic distance is not used.
// - SPL = S * l / max(p, l), l = geodesic distance of the start cell, p = sum of
//   |p_i - p_{i-1}|; with max(p, l) = 0 the ratio is 1. l must be finite.
// - SoftSPL = max(0, 1 - d_T / d_0) * l / max(l, p), d_0 = l, d_T = DTG; with d_0 = 0 the
//   progress term is 1 if d_T = 0, else 0. DTG = geodesic distance of the final cell (inf
//   if it is off the navigable, reachable grid).
// - ECR = |reachable AND explored| / |reachable| in cells (equal-area cells, so m^2 ratio).
// - LSR: windows are W = 6 consecutive states steps[s..s+W-1] with s >= sweep_steps (12),
//   so the first window holds only the transitions after the sweep; count N - W + 1 - 12.
//   A window scans iff |p_{s+W-1} - p_s| < 0.3 m (net translation) and
//   sum_{k=s+1}^{s+W-1} |wrap(yaw_k - yaw_{k-1})| > 60 deg.
// - PMR: windows are W = 15 consecutive states steps[s..s+W-1], s >= 0 (count N - W + 1).
//   A window probes iff max_k |p_k - p_s| > 1.0 m and |p_{s+W-1} - p_s| <= 0.5 m.
// - RRR: over steps i = 1..N-1 (count N - 1). Step i is redundant iff
//   explored_area_i - explored_area_{i-1} <= 0 and it is a revisit: some earlier state j < i
//   has |p_j - p_i| <= 0.3 m and some state k with j < k < i has |p_k - p_i| > 0.3 m (the
//   agent was here, left the 0.3 m disc and came back; lingering or turning in place and
//   short forward moves are not revisits). Needs explored_area on every step.
// - Commit rate: over steps (all N) with target_available = true, the fraction with
//   target_chosen = true. target_chosen without an available target is invalid.
// A ratio with a zero denominator is undefined (Ratio::defined() false, value 0).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "intentnav/core/status.h"
#include "intentnav/planning/geodesic_field.h"

namespace intentnav::sim {

enum class Action : int {
  kStop = 0,
  kMoveForward = 1,
  kTurnLeft = 2,
  kTurnRight = 3,
  kLookUp = 4,
  kLookDown = 5,
  kOther = 6,  // e.g. a continuous-control step on a real robot
};

struct TrajectoryStep {
  double x = 0;    // m, world
  double y = 0;    // m, world
  double yaw = 0;  // rad, counter-clockwise from +x
  Action action = Action::kMoveForward;
  std::optional<double> explored_area;   // m^2 explored so far (RRR needs it on every step)
  std::optional<bool> target_available;  // a target candidate was offered to the selector
  bool target_chosen = false;            // the selector chose it (only if available)
};

struct Trajectory {
  std::vector<TrajectoryStep> steps;
};

struct Ratio {
  double value = 0;  // numerator / denominator, 0 when undefined
  int64_t numerator = 0;
  int64_t denominator = 0;
  bool defined() const { return denominator > 0; }
};

struct EpisodeMetricsOptions {
  double success_distance = 0.1;                       // m
  int32_t sweep_steps = 12;                            // opening panoramic sweep, excluded from LSR
  int32_t lsr_window = 6;                              // states
  double lsr_max_translation = 0.3;                    // m
  double lsr_min_heading_change = 1.0471975511965976;  // rad (60 deg)
  int32_t pmr_window = 15;                             // states
  double pmr_min_excursion = 1.0;                      // m
  double pmr_return_distance = 0.5;                    // m
  double rrr_radius = 0.3;                             // m
};

struct EpisodeMetrics {
  bool called_stop = false;
  bool success = false;
  double spl = 0;
  double soft_spl = 0;
  double dtg = 0;                        // m, geodesic at the end (may be inf)
  double geodesic_start = 0;             // m, l = d_0
  double path_length = 0;                // m, p
  double final_view_point_distance = 0;  // m, Euclidean, used for success
  Ratio ecr, lsr, pmr, rrr, commit_rate;
};

// Optional ECR input: reachable free cells (e.g. planning::GeodesicField::ReachableMask() of a
// field from the start cell) and the explored cells at termination, on the same window.
struct CoverageMasks {
  const planning::GridMask* reachable = nullptr;
  const planning::GridMask* explored = nullptr;
};

// Scalar pieces (distances in m). NaN is kNonFinite; negative values, or an infinite
// geodesic_start / path_length, are kInvalidArgument. final_distance may be +inf.
Status Spl(bool success, double geodesic_start, double path_length, double* out);
Status SoftSpl(double geodesic_start, double final_distance, double path_length, double* out);

// Sum of Euclidean displacements between consecutive states.
Status PathLength(const Trajectory& trajectory, double* out);
Status ExplorationCoverage(const planning::GridMask& reachable, const planning::GridMask& explored,
                           Ratio* out);
Status LocalScanningRatio(const Trajectory& trajectory, const EpisodeMetricsOptions& options,
                          Ratio* out);
Status ProbingMotionRatio(const Trajectory& trajectory, const EpisodeMetricsOptions& options,
                          Ratio* out);
Status RedundantRevisitRatio(const Trajectory& trajectory, const EpisodeMetricsOptions& options,
                             Ratio* out);
Status TargetCommitRate(const Trajectory& trajectory, Ratio* out);

// Everything for one episode. goal_field: geodesic field from the goal view-point cells.
// view_points: world (x, y) of the goal view points (success test). ECR is computed when
// coverage is given with both masks, otherwise left undefined; RRR is undefined when the
// trajectory has no explored_area. On error *out is unchanged.
Status EvaluateEpisode(const Trajectory& trajectory,
                       const std::vector<Eigen::Vector2d>& view_points,
                       const planning::GeodesicField& goal_field,
                       const EpisodeMetricsOptions& options, EpisodeMetrics* out,
                       const CoverageMasks* coverage = nullptr);

struct AggregateMetrics {
  int32_t episodes = 0;
  double success_rate = 0;      // %, like the paper
  double spl = 0;               // %
  double soft_spl = 0;          // %
  double dtg = 0;               // m, mean over episodes with a finite DTG
  int32_t dtg_unreachable = 0;  // episodes with an infinite DTG (left out of dtg)
  // Means of the per-episode ratios over the episodes where each is defined (fractions).
  double ecr = 0, lsr = 0, pmr = 0, rrr = 0, commit_rate = 0;
  int32_t ecr_episodes = 0, lsr_episodes = 0, pmr_episodes = 0, rrr_episodes = 0,
          commit_rate_episodes = 0;
};

// Empty input is kInvalidArgument.
Status Aggregate(const std::vector<EpisodeMetrics>& episodes, AggregateMetrics* out);

}  // namespace intentnav::sim
