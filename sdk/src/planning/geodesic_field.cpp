#include "intentnav/planning/geodesic_field.h"

#include <cmath>
#include <functional>
#include <queue>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace intentnav::planning {
namespace {

Status ValidateMask(const GridMask& m, const char* what) {
  if (!std::isfinite(m.resolution))
    return Status(StatusCode::kNonFinite, std::string(what) + ": resolution is not finite");
  if (m.resolution <= 0)
    return Status(StatusCode::kInvalidArgument, std::string(what) + ": resolution must be > 0");
  if (m.window.rows <= 0 || m.window.cols <= 0)
    return Status(StatusCode::kInvalidArgument,
                  std::string(what) + ": window must have rows > 0 and cols > 0");
  if (m.cells.size() != m.window.area())
    return Status(StatusCode::kSizeMismatch,
                  std::string(what) + ": mask has " + std::to_string(m.cells.size()) +
                      " cells, window needs " + std::to_string(m.window.area()));
  return Status::Ok();
}

}  // namespace

Status NavigableFromOccupancy(const GridMask& occupancy, double agent_radius, GridMask* navigable) {
  if (navigable == nullptr)
    return Status(StatusCode::kNullArgument, "NavigableFromOccupancy: navigable is null");
  INTENTNAV_RETURN_IF_ERROR(ValidateMask(occupancy, "NavigableFromOccupancy"));
  if (!std::isfinite(agent_radius))
    return Status(StatusCode::kNonFinite, "NavigableFromOccupancy: agent_radius is not finite");
  if (agent_radius < 0)
    return Status(StatusCode::kInvalidArgument,
                  "NavigableFromOccupancy: agent_radius must be >= 0");

  const int rows = occupancy.window.rows, cols = occupancy.window.cols;
  cv::Mat occ(rows, cols, CV_8UC1, const_cast<uint8_t*>(occupancy.cells.data()));
  cv::Mat free_mask;  // 255 on free cells, 0 on occupied: distanceTransform measures to the zeros
  cv::compare(occ, 0, free_mask, cv::CMP_EQ);

  GridMask out;
  out.window = occupancy.window;
  out.resolution = occupancy.resolution;
  out.cells.assign(occupancy.cells.size(), 0);
  if (cv::countNonZero(free_mask) == rows * cols) {
    out.cells.assign(out.cells.size(), 1);
  } else {
    cv::Mat dist;
    cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    // (d - 0.5) * r >= radius, with a small tolerance for the float transform.
    const double min_cells = agent_radius / occupancy.resolution + 0.5 - 1e-6;
    for (int r = 0; r < rows; ++r) {
      const float* d = dist.ptr<float>(r);
      const uint8_t* o = occ.ptr<uint8_t>(r);
      for (int c = 0; c < cols; ++c)
        out.cells[static_cast<std::size_t>(r) * cols + c] =
            (o[c] == 0 && d[c] >= min_cells) ? 1 : 0;
    }
  }
  *navigable = std::move(out);
  return Status::Ok();
}

Status GeodesicField::Compute(const GridMask& navigable,
                              const std::vector<map::CellIndex>& sources) {
  INTENTNAV_RETURN_IF_ERROR(ValidateMask(navigable, "GeodesicField"));
  if (sources.empty())
    return Status(StatusCode::kInvalidArgument, "GeodesicField: no source cells");
  const map::CellRect& w = navigable.window;
  for (const map::CellIndex& s : sources) {
    if (!w.Contains(s))
      return Status(StatusCode::kIndexOutOfRange,
                    "GeodesicField: source cell (" + std::to_string(s.row) + ", " +
                        std::to_string(s.col) + ") is outside the window");
  }

  const int32_t rows = w.rows, cols = w.cols;
  const double r = navigable.resolution;
  const double diag = std::sqrt(2.0) * r;
  std::vector<double> dist(navigable.cells.size(), kUnreachable);
  auto free_at = [&](int32_t rr, int32_t cc) {
    return rr >= 0 && rr < rows && cc >= 0 && cc < cols &&
           navigable.cells[static_cast<std::size_t>(rr) * cols + cc] != 0;
  };

  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  int32_t used = 0;
  for (const map::CellIndex& s : sources) {
    const int32_t rr = s.row - w.row0, cc = s.col - w.col0;
    if (!free_at(rr, cc)) continue;
    const std::size_t i = static_cast<std::size_t>(rr) * cols + cc;
    if (dist[i] != 0.0) {
      dist[i] = 0.0;
      queue.emplace(0.0, i);
    }
    ++used;
  }

  static constexpr int kDr[8] = {-1, 1, 0, 0, -1, -1, 1, 1};
  static constexpr int kDc[8] = {0, 0, -1, 1, -1, 1, -1, 1};
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > dist[i]) continue;
    const int32_t rr = static_cast<int32_t>(i / cols), cc = static_cast<int32_t>(i % cols);
    for (int k = 0; k < 8; ++k) {
      const int32_t nr = rr + kDr[k], nc = cc + kDc[k];
      if (!free_at(nr, nc)) continue;
      double step = r;
      if (k >= 4) {
        const bool a = free_at(rr + kDr[k], cc), b = free_at(rr, cc + kDc[k]);
        if (options_.strict_corners ? !(a && b) : !(a || b)) continue;
        step = diag;
      }
      const std::size_t j = static_cast<std::size_t>(nr) * cols + nc;
      if (d + step < dist[j]) {
        dist[j] = d + step;
        queue.emplace(dist[j], j);
      }
    }
  }

  window_ = w;
  resolution_ = r;
  dist_ = std::move(dist);
  sources_used_ = used;
  return Status::Ok();
}

Status GeodesicField::ComputeFromWorld(const GridMask& navigable,
                                       const std::vector<Eigen::Vector2d>& sources) {
  INTENTNAV_RETURN_IF_ERROR(ValidateMask(navigable, "GeodesicField"));
  const map::GridGeometry geometry(navigable.resolution);
  std::vector<map::CellIndex> cells;
  cells.reserve(sources.size());
  for (const Eigen::Vector2d& p : sources) {
    if (!p.allFinite())
      return Status(StatusCode::kNonFinite, "GeodesicField: source point is not finite");
    if (std::abs(p.x()) / navigable.resolution > 1e9 ||
        std::abs(p.y()) / navigable.resolution > 1e9)
      return Status(StatusCode::kIndexOutOfRange,
                    "GeodesicField: source point is outside the window");
    cells.push_back(geometry.WorldToCell(p.x(), p.y()));
  }
  return Compute(navigable, cells);
}

double GeodesicField::DistanceAtCell(map::CellIndex cell) const {
  if (dist_.empty() || !window_.Contains(cell)) return kUnreachable;
  return dist_[static_cast<std::size_t>(cell.row - window_.row0) * window_.cols +
               (cell.col - window_.col0)];
}

double GeodesicField::DistanceAt(double x, double y) const {
  if (!std::isfinite(x) || !std::isfinite(y) || dist_.empty()) return kUnreachable;
  if (std::abs(x) / resolution_ > 1e9 || std::abs(y) / resolution_ > 1e9) return kUnreachable;
  return DistanceAtCell(map::GridGeometry(resolution_).WorldToCell(x, y));
}

GridMask GeodesicField::ReachableMask() const {
  GridMask m;
  m.window = window_;
  m.resolution = resolution_;
  m.cells.resize(dist_.size());
  for (std::size_t i = 0; i < dist_.size(); ++i) m.cells[i] = std::isfinite(dist_[i]) ? 1 : 0;
  return m;
}

}  // namespace intentnav::planning
