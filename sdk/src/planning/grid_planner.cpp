#include "intentnav/planning/grid_planner.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <unordered_set>

#include <opencv2/imgproc.hpp>

#include "intentnav/map/cell_flags.h"

namespace intentnav::planning {
Status GridPlanner::SetMap(const uint8_t* flags, const map::CellRect& window, double resolution) {
  if (flags == nullptr) return Status(StatusCode::kNullArgument, "planner flags are NULL");
  if (window.rows <= 0 || window.cols <= 0 || window.area() > (1u << 26)) {
    return Status(StatusCode::kSizeMismatch, "planner window must be 1..2^26 cells");
  }
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    return Status(StatusCode::kInvalidArgument, "planner resolution must be positive");
  }
  planning::GridMask occupancy;
  occupancy.window = window;
  occupancy.resolution = resolution;
  occupancy.cells.resize(window.area());
  for (std::size_t i = 0; i < occupancy.cells.size(); ++i)
    occupancy.cells[i] = (flags[i] & map::kOccupied) ? 255 : 0;
  planning::GridMask clear;
  INTENTNAV_RETURN_IF_ERROR(
      planning::NavigableFromOccupancy(occupancy, options_.robot_radius, &clear));
  if (!options_.unknown_traversable) {
    // Far floor is sampled sparser than the grid (one image row spans > 1 cell beyond ~4 m),
    // leaving one-cell unexplored stripes across corridors: a 3x3 closing of the explored
    // layer (as the frontier extractor does) bridges them; larger holes stay unknown.
    cv::Mat explored(window.rows, window.cols, CV_8UC1);
    for (std::size_t i = 0; i < clear.cells.size(); ++i)
      explored.data[i] = (flags[i] & map::kExplored) ? 255 : 0;
    if (options_.close_explored) {
      cv::morphologyEx(explored, explored, cv::MORPH_CLOSE,
                       cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
    }
    for (std::size_t i = 0; i < clear.cells.size(); ++i) {
      if (!explored.data[i]) clear.cells[i] = 0;
    }
  }
  traversable_ = std::move(clear);
  step_factor_.clear();
  if (options_.clearance > 0.0 && options_.clearance_weight > 0.0) {
    // Distance (cells) from each cell to the nearest occupied one.
    cv::Mat free_space(window.rows, window.cols, CV_8UC1), distance;
    for (std::size_t i = 0; i < occupancy.cells.size(); ++i)
      free_space.data[i] = occupancy.cells[i] ? 0 : 255;
    cv::distanceTransform(free_space, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    const double inner = options_.robot_radius, outer = inner + options_.clearance;
    step_factor_.resize(window.area());
    for (std::size_t i = 0; i < step_factor_.size(); ++i) {
      const double d = distance.ptr<float>()[i] * resolution;
      const double x = std::clamp((outer - d) / (outer - inner), 0.0, 1.0);
      step_factor_[i] = static_cast<float>(1.0 + options_.clearance_weight * x);
    }
  }
  return Status::Ok();
}

bool GridPlanner::Traversable(map::CellIndex c) const {
  const map::CellRect& w = traversable_.window;
  if (traversable_.cells.empty() || !w.Contains(c)) return false;
  return traversable_.cells[static_cast<std::size_t>(c.row - w.row0) * w.cols + (c.col - w.col0)] !=
         0;
}

bool GridPlanner::InPocket(map::CellIndex cell, std::size_t min_cells,
                           std::vector<uint8_t>* pocket) const {
  const map::CellRect& w = traversable_.window;
  auto index = [&](map::CellIndex c) {
    return static_cast<std::size_t>(c.row - w.row0) * w.cols + (c.col - w.col0);
  };
  if ((*pocket)[index(cell)]) return true;
  // Bounded flood fill with the planner's moves (no corner cutting): stops as soon as the
  // region is known to be large, so a non-pocket costs at most min_cells visits.
  std::vector<map::CellIndex> queue{cell};
  std::unordered_set<std::size_t> mark{index(cell)};
  static constexpr int kDr[8] = {-1, 1, 0, 0, -1, -1, 1, 1};
  static constexpr int kDc[8] = {0, 0, -1, 1, -1, 1, -1, 1};
  for (std::size_t head = 0; head < queue.size(); ++head) {
    if (queue.size() >= min_cells) return false;
    const map::CellIndex c = queue[head];
    for (int k = 0; k < 8; ++k) {
      const map::CellIndex n{c.row + kDr[k], c.col + kDc[k]};
      if (!Traversable(n) || mark.count(index(n))) continue;
      if (k >= 4 &&
          (!Traversable({c.row + kDr[k], c.col}) || !Traversable({c.row, c.col + kDc[k]})))
        continue;
      mark.insert(index(n));
      queue.push_back(n);
    }
  }
  if (queue.size() >= min_cells) return false;
  for (std::size_t i : mark) (*pocket)[i] = 1;
  return true;
}

Status GridPlanner::Snap(map::CellIndex cell, map::CellIndex* out) const {
  if (traversable_.cells.empty()) return Status(StatusCode::kNotReady, "planner has no map");
  const double res = traversable_.resolution;
  const int32_t r = static_cast<int32_t>(std::ceil(options_.snap_radius / res));
  // Traversable cells of the snap disc, nearest first (ties in scan order: deterministic).
  std::vector<std::pair<int64_t, map::CellIndex>> near;
  for (int32_t dr = -r; dr <= r; ++dr) {
    for (int32_t dc = -r; dc <= r; ++dc) {
      const int64_t d2 = static_cast<int64_t>(dr) * dr + static_cast<int64_t>(dc) * dc;
      if (d2 > static_cast<int64_t>(r) * r) continue;
      const map::CellIndex c{cell.row + dr, cell.col + dc};
      if (Traversable(c)) near.emplace_back(d2, c);
    }
  }
  if (near.empty())
    return Status(StatusCode::kNotReady, "no traversable cell near the requested cell");
  std::stable_sort(near.begin(), near.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  const std::size_t min_cells =
      static_cast<std::size_t>(std::max(1.0, options_.min_region_area / (res * res)));
  if (min_cells > 1) {
    std::vector<uint8_t> pocket(traversable_.window.area(), 0);
    for (const auto& [d2, c] : near) {
      if (!InPocket(c, min_cells, &pocket)) {
        *out = c;
        return Status::Ok();
      }
    }
  }
  *out = near.front().second;
  return Status::Ok();
}

Status GridPlanner::PlanPath(map::CellIndex start, map::CellIndex goal,
                             std::vector<map::CellIndex>* path, double* length) const {
  if (path == nullptr) return Status(StatusCode::kNullArgument, "path output is NULL");
  map::CellIndex s, g;
  INTENTNAV_RETURN_IF_ERROR(Snap(start, &s));
  INTENTNAV_RETURN_IF_ERROR(Snap(goal, &g));
  const map::CellRect& w = traversable_.window;
  const double res = traversable_.resolution, diag = std::sqrt(2.0) * res;
  auto index = [&](map::CellIndex c) {
    return static_cast<std::size_t>(c.row - w.row0) * w.cols + (c.col - w.col0);
  };
  auto heuristic = [&](map::CellIndex c) {
    const double dr = std::abs(c.row - g.row), dc = std::abs(c.col - g.col);
    return res * (std::max(dr, dc) - std::min(dr, dc)) + diag * std::min(dr, dc);
  };
  std::vector<double> cost(w.area(), std::numeric_limits<double>::infinity());
  std::vector<int64_t> parent(w.area(), -1);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  cost[index(s)] = 0.0;
  open.emplace(heuristic(s), index(s));
  static constexpr int kDr[8] = {-1, 1, 0, 0, -1, -1, 1, 1};
  static constexpr int kDc[8] = {0, 0, -1, 1, -1, 1, -1, 1};
  const std::size_t goal_index = index(g);
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    const map::CellIndex c{static_cast<int32_t>(i / w.cols) + w.row0,
                           static_cast<int32_t>(i % w.cols) + w.col0};
    if (f > cost[i] + heuristic(c) + 1e-12) continue;  // stale entry
    if (i == goal_index) break;
    for (int k = 0; k < 8; ++k) {
      const map::CellIndex n{c.row + kDr[k], c.col + kDc[k]};
      if (!Traversable(n)) continue;
      double step = res;
      if (k >= 4) {
        if (!Traversable({c.row + kDr[k], c.col}) || !Traversable({c.row, c.col + kDc[k]}))
          continue;
        step = diag;
      }
      const std::size_t j = index(n);
      if (!step_factor_.empty()) step *= step_factor_[j];
      if (cost[i] + step < cost[j]) {
        cost[j] = cost[i] + step;
        parent[j] = static_cast<int64_t>(i);
        open.emplace(cost[j] + heuristic(n), j);
      }
    }
  }
  if (!std::isfinite(cost[goal_index]))
    return Status(StatusCode::kNotReady, "goal is not reachable");
  std::vector<map::CellIndex> out;
  for (int64_t i = static_cast<int64_t>(goal_index); i >= 0; i = parent[i]) {
    out.push_back(
        {static_cast<int32_t>(i / w.cols) + w.row0, static_cast<int32_t>(i % w.cols) + w.col0});
  }
  std::reverse(out.begin(), out.end());
  if (length) {
    // Metres along the path (the cost is more where the path passes near obstacles).
    double metres = 0.0;
    for (std::size_t k = 1; k < out.size(); ++k)
      metres += out[k].row != out[k - 1].row && out[k].col != out[k - 1].col ? diag : res;
    *length = metres;
  }
  *path = std::move(out);
  return Status::Ok();
}

Status GridPlanner::DistanceField(map::CellIndex source, planning::GeodesicField* field) const {
  if (field == nullptr) return Status(StatusCode::kNullArgument, "field output is NULL");
  map::CellIndex s;
  INTENTNAV_RETURN_IF_ERROR(Snap(source, &s));
  planning::GeodesicField computed(planning::NoCornerCutting());
  INTENTNAV_RETURN_IF_ERROR(computed.Compute(traversable_, {s}));
  *field = std::move(computed);
  return Status::Ok();
}

}  // namespace intentnav::planning
