#include "intentnav/sim/dds_robots/local_planner.h"

#include <algorithm>
#include <cmath>

namespace intentnav::sim::dds_robots {
namespace {

map::CellIndex CellOf(const Eigen::Vector2d& p, double r) {
  return {static_cast<int32_t>(std::floor(-p.y() / r)),
          static_cast<int32_t>(std::floor(p.x() / r))};
}
Eigen::Vector2d CentreOf(map::CellIndex c, double r) {
  return {(c.col + 0.5) * r, -(c.row + 0.5) * r};
}

// The neighbour (or `cell` itself) with the lowest field value; *d gets it.
map::CellIndex Downhill(const planning::GeodesicField& f, map::CellIndex cell, double* d) {
  map::CellIndex best = cell;
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc) {
      const map::CellIndex nb{cell.row + dr, cell.col + dc};
      const double x = f.DistanceAtCell(nb);
      if (x < *d) *d = x, best = nb;
    }
  return best;
}

}  // namespace

LocalPlanner::LocalPlanner(const WorldGrid& grid, const LocalPlannerOptions& options)
    : grid_(grid), agent_(&grid_), o_(options) {}

void LocalPlanner::Blocked(const Eigen::Vector2d& p, double yaw) {
  planning::GridMask& m = grid_.navigable;
  const double r = m.resolution;
  const Eigen::Vector2d ahead = p + 2.0 * r * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
  const map::CellIndex c = CellOf(ahead, r);
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc) {
      const map::CellIndex x{c.row + dr, c.col + dc};
      if (m.window.Contains(x) && CellOf(p, r) != x) {
        m.cells[static_cast<std::size_t>(x.row - m.window.row0) * m.window.cols +
                (x.col - m.window.col0)] = 0;
      }
    }
  if (has_goal_) (void)SetWaypoint(waypoint_);
}

bool LocalPlanner::SetWaypoint(const Eigen::Vector2d& w) {
  waypoint_ = w;
  const WorldGrid& g = grid_;
  const double r = g.navigable.resolution;
  const map::CellIndex c = CellOf(w, r);
  const int32_t n = static_cast<int32_t>(std::ceil(o_.snap_radius / r));
  double best = 1e300;
  bool found = false;
  Eigen::Vector2d snapped = w;
  for (int32_t dr = -n; dr <= n; ++dr) {
    for (int32_t dc = -n; dc <= n; ++dc) {
      const Eigen::Vector2d p = CentreOf({c.row + dr, c.col + dc}, r);
      const double d = (p - w).norm();
      if (d < best && d <= o_.snap_radius && g.Navigable(p.x(), p.y())) {
        best = d;
        snapped = p;
        found = true;
      }
    }
  }
  has_goal_ = false;
  had_goal_ = true;
  if (!found) return false;
  planning::GeodesicField f(planning::NoCornerCutting());
  if (!f.ComputeFromWorld(g.navigable, {snapped}).ok()) return false;
  field_ = std::move(f);
  goal_ = g.Navigable(w.x(), w.y()) ? w : snapped;
  has_goal_ = true;
  return true;
}

PlannerTwist LocalPlanner::Command(const Eigen::Vector2d& p, double yaw) const {
  PlannerTwist v;
  if (!has_goal_) {
    if (o_.spin_without_waypoint && !had_goal_) v.wz = 0.5 * o_.max_turn_rate;
    return v;
  }
  const double to_goal = (goal_ - p).norm();
  if (to_goal <= o_.arrive_distance) return v;
  const double r = field_.resolution();
  map::CellIndex cur = CellOf(p, r);
  double d = field_.DistanceAtCell(cur);
  if (!std::isfinite(d)) cur = Downhill(field_, cur, &d);  // on a cell edge
  if (!std::isfinite(d)) return v;                         // no path from here: hold still
  Eigen::Vector2d aim = goal_;
  if (d > 0.0) {
    aim = CentreOf(cur, r);
    double walked = 0.0;
    while (walked < o_.lookahead && d > 0.0) {
      double dn = d;
      const map::CellIndex next = Downhill(field_, cur, &dn);
      if (next == cur) break;
      walked += d - dn;
      cur = next;
      d = dn;
      const Eigen::Vector2d c = d <= 0.0 ? goal_ : CentreOf(cur, r);
      if (!agent_.SegmentFree(p, c)) break;
      aim = c;
    }
  }
  const Eigen::Vector2d delta = aim - p;
  if (delta.norm() < 1e-6) return v;
  const double e = std::remainder(std::atan2(delta.y(), delta.x()) - yaw, 2.0 * M_PI);
  v.wz = std::clamp(o_.heading_gain * e, -o_.max_turn_rate, o_.max_turn_rate);
  if (std::fabs(e) < o_.turn_in_place) {
    const double remaining = std::max(d, to_goal);
    v.vx = std::min(o_.max_speed, 1.0 * remaining + 0.05) * std::cos(e);
  }
  return v;
}

}  // namespace intentnav::sim::dds_robots
