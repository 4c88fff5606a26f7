#include "intentnav/runtime/search_space.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "intentnav/core/log.h"
#include "intentnav/core/pose.h"

namespace intentnav::runtime {

namespace {

// A given-up frontier suppresses frontiers within this distance for the goal.
constexpr double kBlacklistRadius = 0.75;
// Bump-marked cells remembered for recovery (45 per mark at the default radius).
constexpr std::size_t kMaxBumpCells = 1u << 16;
// Planned poses this close to the agent are not footprint-checked (it already stands there).
constexpr double kStartSlack = 0.3;  // m

using Clock = LatencyClock;

// Smallest rectangle holding both, in cells.
map::CellRect Union(const map::CellRect& a, const map::CellRect& b) {
  const int32_t r0 = std::min(a.row0, b.row0), c0 = std::min(a.col0, b.col0);
  const int32_t r1 = std::max(a.row0 + a.rows, b.row0 + b.rows);
  const int32_t c1 = std::max(a.col0 + a.cols, b.col0 + b.cols);
  return map::CellRect{r0, c0, r1 - r0, c1 - c0};
}

map::CellRect Intersect(const map::CellRect& a, const map::CellRect& b) {
  const int32_t r0 = std::max(a.row0, b.row0), c0 = std::max(a.col0, b.col0);
  const int32_t r1 = std::min(a.row0 + a.rows, b.row0 + b.rows);
  const int32_t c1 = std::min(a.col0 + a.cols, b.col0 + b.cols);
  return map::CellRect{r0, c0, std::max(0, r1 - r0), std::max(0, c1 - c0)};
}

map::CellRect Around(map::CellIndex c, int32_t margin) {
  return map::CellRect{c.row - margin, c.col - margin, 2 * margin + 1, 2 * margin + 1};
}

Eigen::Vector2d AgentOf(const map::BevMap& map) { return map.agent_pose().translation().head<2>(); }

}  // namespace

SearchSpace::SearchSpace(const NavigatorOptions& o)
    : options_(o), extractor_(o.frontier), planner_(o.planner), footprint_(o.footprint) {}

void SearchSpace::OnGoal() {
  blacklist_.clear();
  recoveries_ = 0;
  dirty_ = true;
}

void SearchSpace::OnReset() {
  frontiers_.clear();
  blacklist_.clear();
  bump_cells_.clear();
  recoveries_ = 0;
  dirty_ = true;
}

map::CellRect SearchSpace::FrontierWindow(const map::BevMap& map) const {
  return options_.frontier_window == MapWindow::kLocal ? map.LocalWindow() : map.GlobalWindow();
}

bool SearchSpace::Blacklisted(const Eigen::Vector2d& p) const {
  for (const Eigen::Vector2d& b : blacklist_)
    if ((b - p).norm() < kBlacklistRadius) return true;
  return false;
}

void SearchSpace::GiveUp(const Eigen::Vector2d& p) {
  blacklist_.push_back(p);
  dirty_ = true;
}

Status SearchSpace::Refresh(const map::BevMap& map, const cv::Mat* birth_frame, double birth_stamp,
                            candidates::VisualMemory* memory, LatencyStats* latency) {
  if (!dirty_) return Status::Ok();
  const auto t0 = Clock::now();
  std::vector<frontier::Frontier> f;
  INTENTNAV_RETURN_IF_ERROR(extractor_.Extract(map, FrontierWindow(map), &f));
  f.erase(std::remove_if(f.begin(), f.end(),
                         [&](const frontier::Frontier& x) { return Blacklisted(x.position); }),
          f.end());
  if (birth_frame != nullptr) {
    for (const frontier::Frontier& x : f) {
      INTENTNAV_RETURN_IF_ERROR(
          memory->RememberFrontier(x.position.x(), x.position.y(), *birth_frame, birth_stamp));
    }
  }
  frontiers_ = std::move(f);
  dirty_ = false;
  latency->Add(LatencyModule::kFrontiers, MsSince(t0));
  return Status::Ok();
}

bool SearchSpace::Recover(map::BevMap* map) {
  if (recoveries_ >= options_.selection.recoveries || (blacklist_.empty() && bump_cells_.empty()))
    return false;
  ++recoveries_;
  Log(LogLevel::kInfo, "navigator: nothing reachable; forgetting " +
                           std::to_string(blacklist_.size()) + " given-up frontiers and " +
                           std::to_string(bump_cells_.size()) + " bump-marked cells (recovery " +
                           std::to_string(recoveries_) + " of " +
                           std::to_string(options_.selection.recoveries) + ")");
  blacklist_.clear();
  for (const map::CellIndex& c : bump_cells_) map->grid().Unset(c, map::kOccupied);
  bump_cells_.clear();
  dirty_ = true;
  return true;
}

Status SearchSpace::LoadPlanner(const map::BevMap& map, const map::CellRect& rect,
                                std::vector<uint8_t>* flags) {
  flags->resize(rect.area());
  map.ReadFlags(rect, flags->data(), static_cast<std::size_t>(rect.cols));
  return planner_.SetMap(flags->data(), rect, options_.map.resolution);
}

map::CellRect SearchSpace::FieldWindow(const map::BevMap& map,
                                       const std::vector<Eigen::Vector2d>& points) const {
  const int32_t margin =
      static_cast<int32_t>(std::ceil(options_.selection.field_margin / options_.map.resolution));
  map::CellRect r = Around(map.agent_cell(), margin);
  for (const Eigen::Vector2d& p : points)
    r = Union(r, Around(map.geometry().WorldToCell(p.x(), p.y()), margin));
  return Intersect(r, map.GlobalWindow());
}

Status SearchSpace::ReachableCandidates(const map::BevMap& map,
                                        const std::deque<Eigen::Vector2d>& trajectory,
                                        const std::vector<frontier::Frontier>& frontier_set,
                                        const std::optional<Eigen::Vector2d>& target_point,
                                        std::vector<candidates::Candidate>* cands,
                                        bool* has_field) {
  std::vector<Eigen::Vector2d> points;
  for (const frontier::Frontier& f : frontier_set) points.push_back(f.position);
  if (target_point) points.push_back(*target_point);
  std::vector<uint8_t> flags;
  INTENTNAV_RETURN_IF_ERROR(LoadPlanner(map, FieldWindow(map, points), &flags));
  planning::GeodesicField field(planning::NoCornerCutting());
  *has_field = planner_.DistanceField(map.agent_cell(), &field).ok();
  candidates::CandidateSetInput in;
  in.frontiers = &frontier_set;
  in.target = target_point;
  in.crop = map.LocalWindow();
  in.resolution = options_.map.resolution;
  in.agent = AgentOf(map);
  in.agent_yaw = YawOf(map.agent_pose());
  in.agent_field = *has_field ? &field : nullptr;
  in.reach_radius = options_.planner.snap_radius;  // what PlanPath will snap to
  INTENTNAV_RETURN_IF_ERROR(candidates::BuildCandidateSet(in, cands));
  candidates::SetTrajectoryDistances(trajectory, cands);
  return Status::Ok();
}

bool SearchSpace::TargetReachable(const map::BevMap& map, double x, double y, TargetReach* r) {
  if (!r->field) {
    const map::CellRect rect = FieldWindow(map, {Eigen::Vector2d(x, y)});
    r->field.emplace(planning::NoCornerCutting());
    r->status = LoadPlanner(map, rect, &r->flags);
    if (r->status.ok()) r->status = planner_.DistanceField(map.agent_cell(), &*r->field);
    if (r->status.ok())
      r->status = footprint_.SetMap(r->flags.data(), rect, options_.map.resolution, false);
  }
  if (!r->status.ok() || !std::isfinite(r->field->DistanceAt(x, y))) return false;
  const Eigen::Vector2d from = AgentOf(map);
  const double yaw = std::atan2(y - from.y(), x - from.x());
  bool collides = true;
  return footprint_.Collides({x, y}, yaw, &collides).ok() && !collides;
}

Status SearchSpace::PlanPath(const map::BevMap& map, const Eigen::Vector2d& goal,
                             std::vector<Eigen::Vector2d>* path) {
  std::vector<uint8_t> flags;
  const map::CellRect rect = FieldWindow(map, {goal});
  const map::CellIndex goal_cell = map.geometry().WorldToCell(goal.x(), goal.y());
  if (!rect.Contains(goal_cell)) {
    return Status(StatusCode::kNotReady, "path goal is outside the global map window");
  }
  INTENTNAV_RETURN_IF_ERROR(LoadPlanner(map, rect, &flags));
  std::vector<map::CellIndex> cells;
  double length = 0.0;
  INTENTNAV_RETURN_IF_ERROR(planner_.PlanPath(map.agent_cell(), goal_cell, &cells, &length));
  std::vector<Eigen::Vector2d> out;
  out.reserve(cells.size() + 1);
  out.push_back(AgentOf(map));
  for (std::size_t i = 1; i < cells.size(); ++i) out.push_back(map.geometry().CellCentre(cells[i]));
  // The footprint along the path (FCL): cut before the first colliding pose. Poses within
  // kStartSlack of the agent are not checked: the robot is already there (hugging a wall it
  // grazes), and cutting them would leave it with no way out.
  INTENTNAV_RETURN_IF_ERROR(footprint_.SetMap(flags.data(), rect, options_.map.resolution, false));
  std::size_t skip = 1;
  while (skip < out.size() && (out[skip] - out[0]).norm() < kStartSlack) ++skip;
  if (skip < out.size()) {
    std::vector<Eigen::Vector2d> rest(out.begin() + static_cast<std::ptrdiff_t>(skip - 1),
                                      out.end());
    int first = -1;
    INTENTNAV_RETURN_IF_ERROR(footprint_.FirstCollision(rest, &first));
    if (first >= 0) {
      const std::size_t keep = std::max<std::size_t>(2, skip - 1 + static_cast<std::size_t>(first));
      if (keep < out.size()) out.resize(keep);
    }
  }
  *path = std::move(out);
  return Status::Ok();
}

void SearchSpace::MarkCollision(map::BevMap* map, const Eigen::Vector2d& position, double yaw) {
  // A strip one robot radius to each side, from just past the radius to one cell beyond.
  const double r = options_.planner.robot_radius, res = options_.map.resolution;
  const Eigen::Vector2d ahead(std::cos(yaw), std::sin(yaw)), side(-ahead.y(), ahead.x());
  for (double d = r + 0.5 * res; d <= r + 2.0 * res + 1e-9; d += 0.5 * res) {
    for (double w = -r; w <= r + 1e-9; w += 0.5 * res) {
      const Eigen::Vector2d p = position + d * ahead + w * side;
      const map::CellIndex c = map->geometry().WorldToCell(p.x(), p.y());
      const uint8_t before = map->grid().Get(c);
      if (before & map::kOccupied) continue;
      map->grid().Set(c, before | map::kOccupied | map::kExplored);
      bump_cells_.push_back(c);
    }
  }
  // Bounded: the oldest marks beyond the cap are kept as obstacles for good.
  while (bump_cells_.size() > kMaxBumpCells) bump_cells_.pop_front();
  dirty_ = true;
}

Status SearchSpace::FootprintCollides(const map::BevMap& map, const Eigen::Vector2d& position,
                                      double yaw, bool* collides) {
  const map::CellIndex c = map.geometry().WorldToCell(position.x(), position.y());
  const map::CellRect rect = Around(c, 64);
  std::vector<uint8_t> flags(rect.area());
  map.ReadFlags(rect, flags.data(), static_cast<std::size_t>(rect.cols));
  INTENTNAV_RETURN_IF_ERROR(footprint_.SetMap(flags.data(), rect, options_.map.resolution, false));
  return footprint_.Collides(position, yaw, collides);
}

Status SearchSpace::Diagnose(map::BevMap* map, const std::deque<Eigen::Vector2d>& trajectory,
                             SearchDiagnostics* out) {
  // The raw frontiers, before the blacklist, so that given-up ones are counted too.
  std::vector<frontier::Frontier> all, open;
  INTENTNAV_RETURN_IF_ERROR(extractor_.Extract(*map, FrontierWindow(*map), &all));
  for (const frontier::Frontier& f : all)
    if (!Blacklisted(f.position)) open.push_back(f);
  std::vector<candidates::Candidate> cands;
  bool has_field = false;
  INTENTNAV_RETURN_IF_ERROR(
      ReachableCandidates(*map, trajectory, open, std::nullopt, &cands, &has_field));
  SearchDiagnostics d;
  if (!bump_cells_.empty()) {
    // Bump marks can cut frontiers off the agent's explored component, so that they are not
    // extracted at all: count what the map would offer without them, then put them back.
    std::vector<uint8_t> was(bump_cells_.size());
    for (std::size_t i = 0; i < bump_cells_.size(); ++i) {
      was[i] = map->grid().Get(bump_cells_[i]) & map::kOccupied;
      map->grid().Unset(bump_cells_[i], map::kOccupied);
    }
    std::vector<frontier::Frontier> without;
    const Status st = extractor_.Extract(*map, FrontierWindow(*map), &without);
    for (std::size_t i = 0; i < bump_cells_.size(); ++i)
      if (was[i]) map->grid().Set(bump_cells_[i], map::kOccupied);
    INTENTNAV_RETURN_IF_ERROR(st);
    d.behind_bump_marks = std::max<int32_t>(0, static_cast<int32_t>(without.size() - all.size()));
  }
  d.frontiers = static_cast<int32_t>(all.size());
  d.given_up = static_cast<int32_t>(all.size() - open.size());
  d.reachable = static_cast<int32_t>(cands.size());
  d.unreachable = static_cast<int32_t>(open.size() - cands.size());
  d.agent_on_planner_mask = has_field;
  d.bump_cells = static_cast<int32_t>(bump_cells_.size());
  d.recoveries = recoveries_;
  *out = d;
  return Status::Ok();
}

}  // namespace intentnav::runtime
