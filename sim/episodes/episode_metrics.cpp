#include "intentnav/sim/episodes/episode_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace intentnav::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

double WrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

double Dist(const TrajectoryStep& a, const TrajectoryStep& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

Ratio MakeRatio(int64_t num, int64_t den) {
  Ratio r;
  r.numerator = num;
  r.denominator = den;
  r.value = den > 0 ? static_cast<double>(num) / static_cast<double>(den) : 0.0;
  return r;
}

Status ValidateTrajectory(const Trajectory& t) {
  if (t.steps.empty()) return Status(StatusCode::kInvalidArgument, "trajectory is empty");
  for (std::size_t i = 0; i < t.steps.size(); ++i) {
    const TrajectoryStep& s = t.steps[i];
    const std::string at = " at step " + std::to_string(i);
    if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.yaw))
      return Status(StatusCode::kNonFinite, "trajectory pose is not finite" + at);
    const int a = static_cast<int>(s.action);
    if (a < static_cast<int>(Action::kStop) || a > static_cast<int>(Action::kOther))
      return Status(StatusCode::kInvalidArgument, "unknown action " + std::to_string(a) + at);
    if (s.explored_area) {
      if (!std::isfinite(*s.explored_area))
        return Status(StatusCode::kNonFinite, "explored_area is not finite" + at);
      if (*s.explored_area < 0)
        return Status(StatusCode::kInvalidArgument, "explored_area is negative" + at);
    }
    if (s.target_chosen && !s.target_available.value_or(false))
      return Status(StatusCode::kInvalidArgument, "target_chosen without an available target" + at);
  }
  return Status::Ok();
}

Status ValidateLength(double v, const char* name) {
  if (std::isnan(v)) return Status(StatusCode::kNonFinite, std::string(name) + " is NaN");
  if (!std::isfinite(v))
    return Status(StatusCode::kInvalidArgument, std::string(name) + " is infinite");
  if (v < 0) return Status(StatusCode::kInvalidArgument, std::string(name) + " is negative");
  return Status::Ok();
}

Status ValidateOptions(const EpisodeMetricsOptions& o) {
  const double lengths[] = {o.success_distance,  o.lsr_max_translation, o.lsr_min_heading_change,
                            o.pmr_min_excursion, o.pmr_return_distance, o.rrr_radius};
  const char* names[] = {"success_distance",  "lsr_max_translation", "lsr_min_heading_change",
                         "pmr_min_excursion", "pmr_return_distance", "rrr_radius"};
  for (int i = 0; i < 6; ++i) INTENTNAV_RETURN_IF_ERROR(ValidateLength(lengths[i], names[i]));
  if (o.sweep_steps < 0) return Status(StatusCode::kInvalidArgument, "sweep_steps is negative");
  if (o.lsr_window < 2) return Status(StatusCode::kInvalidArgument, "lsr_window must be >= 2");
  if (o.pmr_window < 2) return Status(StatusCode::kInvalidArgument, "pmr_window must be >= 2");
  return Status::Ok();
}

double PathLengthUnchecked(const Trajectory& t) {
  double p = 0;
  for (std::size_t i = 1; i < t.steps.size(); ++i) p += Dist(t.steps[i], t.steps[i - 1]);
  return p;
}

}  // namespace

Status Spl(bool success, double geodesic_start, double path_length, double* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "Spl: out is null");
  INTENTNAV_RETURN_IF_ERROR(ValidateLength(geodesic_start, "geodesic_start"));
  INTENTNAV_RETURN_IF_ERROR(ValidateLength(path_length, "path_length"));
  const double denom = std::max(geodesic_start, path_length);
  *out = success ? (denom > 0 ? geodesic_start / denom : 1.0) : 0.0;
  return Status::Ok();
}

Status SoftSpl(double geodesic_start, double final_distance, double path_length, double* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "SoftSpl: out is null");
  INTENTNAV_RETURN_IF_ERROR(ValidateLength(geodesic_start, "geodesic_start"));
  INTENTNAV_RETURN_IF_ERROR(ValidateLength(path_length, "path_length"));
  if (std::isnan(final_distance)) return Status(StatusCode::kNonFinite, "final_distance is NaN");
  if (final_distance < 0) return Status(StatusCode::kInvalidArgument, "final_distance is negative");
  double progress;
  if (geodesic_start > 0) {
    progress = std::max(0.0, 1.0 - final_distance / geodesic_start);
  } else {
    progress = final_distance == 0 ? 1.0 : 0.0;
  }
  const double denom = std::max(geodesic_start, path_length);
  *out = progress * (denom > 0 ? geodesic_start / denom : 1.0);
  return Status::Ok();
}

Status PathLength(const Trajectory& trajectory, double* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "PathLength: out is null");
  INTENTNAV_RETURN_IF_ERROR(ValidateTrajectory(trajectory));
  *out = PathLengthUnchecked(trajectory);
  return Status::Ok();
}

Status ExplorationCoverage(const planning::GridMask& reachable, const planning::GridMask& explored,
                           Ratio* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "ExplorationCoverage: out is null");
  const map::CellRect& a = reachable.window;
  const map::CellRect& b = explored.window;
  if (a.row0 != b.row0 || a.col0 != b.col0 || a.rows != b.rows || a.cols != b.cols)
    return Status(StatusCode::kSizeMismatch,
                  "ExplorationCoverage: reachable and explored windows differ");
  if (reachable.cells.size() != a.area() || explored.cells.size() != b.area())
    return Status(StatusCode::kSizeMismatch,
                  "ExplorationCoverage: mask size does not match its window");
  int64_t num = 0, den = 0;
  for (std::size_t i = 0; i < reachable.cells.size(); ++i) {
    if (reachable.cells[i] == 0) continue;
    ++den;
    if (explored.cells[i] != 0) ++num;
  }
  if (den == 0)
    return Status(StatusCode::kInvalidArgument, "ExplorationCoverage: no reachable cells");
  *out = MakeRatio(num, den);
  return Status::Ok();
}

Status LocalScanningRatio(const Trajectory& trajectory, const EpisodeMetricsOptions& options,
                          Ratio* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "LocalScanningRatio: out is null");
  INTENTNAV_RETURN_IF_ERROR(ValidateTrajectory(trajectory));
  INTENTNAV_RETURN_IF_ERROR(ValidateOptions(options));
  const auto& s = trajectory.steps;
  const int64_t n = static_cast<int64_t>(s.size()), w = options.lsr_window;
  int64_t num = 0, den = 0;
  for (int64_t b = options.sweep_steps; b + w <= n; ++b) {
    ++den;
    const int64_t e = b + w - 1;
    double turn = 0;
    for (int64_t k = b + 1; k <= e; ++k) turn += std::abs(WrapAngle(s[k].yaw - s[k - 1].yaw));
    if (Dist(s[e], s[b]) < options.lsr_max_translation && turn > options.lsr_min_heading_change)
      ++num;
  }
  *out = MakeRatio(num, den);
  return Status::Ok();
}

Status ProbingMotionRatio(const Trajectory& trajectory, const EpisodeMetricsOptions& options,
                          Ratio* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "ProbingMotionRatio: out is null");
  INTENTNAV_RETURN_IF_ERROR(ValidateTrajectory(trajectory));
  INTENTNAV_RETURN_IF_ERROR(ValidateOptions(options));
  const auto& s = trajectory.steps;
  const int64_t n = static_cast<int64_t>(s.size()), w = options.pmr_window;
  int64_t num = 0, den = 0;
  for (int64_t b = 0; b + w <= n; ++b) {
    ++den;
    const int64_t e = b + w - 1;
    double excursion = 0;
    for (int64_t k = b + 1; k <= e; ++k) excursion = std::max(excursion, Dist(s[k], s[b]));
    if (excursion > options.pmr_min_excursion && Dist(s[e], s[b]) <= options.pmr_return_distance)
      ++num;
  }
  *out = MakeRatio(num, den);
  return Status::Ok();
}

Status RedundantRevisitRatio(const Trajectory& trajectory, const EpisodeMetricsOptions& options,
                             Ratio* out) {
  if (out == nullptr)
    return Status(StatusCode::kNullArgument, "RedundantRevisitRatio: out is null");
  INTENTNAV_RETURN_IF_ERROR(ValidateTrajectory(trajectory));
  INTENTNAV_RETURN_IF_ERROR(ValidateOptions(options));
  const auto& s = trajectory.steps;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!s[i].explored_area)
      return Status(StatusCode::kInvalidArgument,
                    "RedundantRevisitRatio: explored_area missing at step " + std::to_string(i));
  }
  const double radius = options.rrr_radius;
  int64_t num = 0, den = 0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    ++den;
    if (*s[i].explored_area - *s[i - 1].explored_area > 0) continue;
    bool left = false, revisit = false;
    for (std::size_t j = i; j-- > 0;) {
      if (Dist(s[j], s[i]) > radius) {
        left = true;
      } else if (left) {
        revisit = true;
        break;
      }
    }
    if (revisit) ++num;
  }
  *out = MakeRatio(num, den);
  return Status::Ok();
}

Status TargetCommitRate(const Trajectory& trajectory, Ratio* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "TargetCommitRate: out is null");
  INTENTNAV_RETURN_IF_ERROR(ValidateTrajectory(trajectory));
  int64_t num = 0, den = 0;
  for (const TrajectoryStep& s : trajectory.steps) {
    if (!s.target_available.value_or(false)) continue;
    ++den;
    if (s.target_chosen) ++num;
  }
  *out = MakeRatio(num, den);
  return Status::Ok();
}

Status EvaluateEpisode(const Trajectory& trajectory,
                       const std::vector<Eigen::Vector2d>& view_points,
                       const planning::GeodesicField& goal_field,
                       const EpisodeMetricsOptions& options, EpisodeMetrics* out,
                       const CoverageMasks* coverage) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "EvaluateEpisode: out is null");
  INTENTNAV_RETURN_IF_ERROR(ValidateTrajectory(trajectory));
  INTENTNAV_RETURN_IF_ERROR(ValidateOptions(options));
  if (view_points.empty())
    return Status(StatusCode::kInvalidArgument, "EvaluateEpisode: no goal view points");
  for (const Eigen::Vector2d& v : view_points) {
    if (!v.allFinite())
      return Status(StatusCode::kNonFinite, "EvaluateEpisode: view point is not finite");
  }
  if (goal_field.empty())
    return Status(StatusCode::kNotReady, "EvaluateEpisode: goal field not computed");

  const auto& s = trajectory.steps;
  EpisodeMetrics m;
  m.geodesic_start = goal_field.DistanceAt(s.front().x, s.front().y);
  if (!std::isfinite(m.geodesic_start))
    return Status(StatusCode::kInvalidArgument,
                  "EvaluateEpisode: start position has no finite geodesic distance to the goal");
  m.dtg = goal_field.DistanceAt(s.back().x, s.back().y);
  m.path_length = PathLengthUnchecked(trajectory);
  m.final_view_point_distance = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& v : view_points)
    m.final_view_point_distance =
        std::min(m.final_view_point_distance, std::hypot(s.back().x - v.x(), s.back().y - v.y()));
  m.called_stop = s.size() >= 2 && s.back().action == Action::kStop;
  m.success = m.called_stop && m.final_view_point_distance <= options.success_distance;
  INTENTNAV_RETURN_IF_ERROR(Spl(m.success, m.geodesic_start, m.path_length, &m.spl));
  INTENTNAV_RETURN_IF_ERROR(SoftSpl(m.geodesic_start, m.dtg, m.path_length, &m.soft_spl));

  if (coverage != nullptr && coverage->reachable != nullptr && coverage->explored != nullptr)
    INTENTNAV_RETURN_IF_ERROR(
        ExplorationCoverage(*coverage->reachable, *coverage->explored, &m.ecr));
  INTENTNAV_RETURN_IF_ERROR(LocalScanningRatio(trajectory, options, &m.lsr));
  INTENTNAV_RETURN_IF_ERROR(ProbingMotionRatio(trajectory, options, &m.pmr));
  const bool has_area = std::all_of(
      s.begin(), s.end(), [](const TrajectoryStep& t) { return t.explored_area.has_value(); });
  const bool any_area = std::any_of(
      s.begin(), s.end(), [](const TrajectoryStep& t) { return t.explored_area.has_value(); });
  if (any_area && !has_area)
    return Status(StatusCode::kInvalidArgument,
                  "EvaluateEpisode: explored_area given on some steps only");
  if (has_area) INTENTNAV_RETURN_IF_ERROR(RedundantRevisitRatio(trajectory, options, &m.rrr));
  INTENTNAV_RETURN_IF_ERROR(TargetCommitRate(trajectory, &m.commit_rate));
  *out = m;
  return Status::Ok();
}

Status Aggregate(const std::vector<EpisodeMetrics>& episodes, AggregateMetrics* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "Aggregate: out is null");
  if (episodes.empty()) return Status(StatusCode::kInvalidArgument, "Aggregate: no episodes");
  AggregateMetrics a;
  a.episodes = static_cast<int32_t>(episodes.size());
  double dtg_sum = 0;
  auto add = [](const Ratio& r, double* sum, int32_t* count) {
    if (!r.defined()) return;
    *sum += r.value;
    ++*count;
  };
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    const EpisodeMetrics& e = episodes[i];
    if (!std::isfinite(e.spl) || !std::isfinite(e.soft_spl) || std::isnan(e.dtg))
      return Status(StatusCode::kNonFinite,
                    "Aggregate: non-finite metric in episode " + std::to_string(i));
    if (e.spl < 0 || e.soft_spl < 0 || e.dtg < 0)
      return Status(StatusCode::kInvalidArgument,
                    "Aggregate: negative metric in episode " + std::to_string(i));
    a.success_rate += e.success ? 1.0 : 0.0;
    a.spl += e.spl;
    a.soft_spl += e.soft_spl;
    if (std::isfinite(e.dtg)) {
      dtg_sum += e.dtg;
    } else {
      ++a.dtg_unreachable;
    }
    add(e.ecr, &a.ecr, &a.ecr_episodes);
    add(e.lsr, &a.lsr, &a.lsr_episodes);
    add(e.pmr, &a.pmr, &a.pmr_episodes);
    add(e.rrr, &a.rrr, &a.rrr_episodes);
    add(e.commit_rate, &a.commit_rate, &a.commit_rate_episodes);
  }
  const double n = static_cast<double>(a.episodes);
  a.success_rate *= 100.0 / n;
  a.spl *= 100.0 / n;
  a.soft_spl *= 100.0 / n;
  const int32_t finite_dtg = a.episodes - a.dtg_unreachable;
  a.dtg = finite_dtg > 0 ? dtg_sum / finite_dtg : std::numeric_limits<double>::infinity();
  auto mean = [](double* sum, int32_t count) { *sum = count > 0 ? *sum / count : 0.0; };
  mean(&a.ecr, a.ecr_episodes);
  mean(&a.lsr, a.lsr_episodes);
  mean(&a.pmr, a.pmr_episodes);
  mean(&a.rrr, a.rrr_episodes);
  mean(&a.commit_rate, a.commit_rate_episodes);
  *out = a;
  return Status::Ok();
}

}  // namespace intentnav::sim
