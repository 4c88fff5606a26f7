#include "intentnav/map/bev_map.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace intentnav::map {

BevMap::BevMap(const BevMapOptions& options) : options_(options), geometry_(options.resolution) {}

void BevMap::Clear() {
  grid_.Clear();
  has_agent_ = false;
  agent_pose_ = Pose3::Identity();
}

CellIndex BevMap::agent_cell() const {
  const Eigen::Vector3d t = agent_pose_.translation();
  return geometry_.WorldToCell(t.x(), t.y());
}

CellRect BevMap::DiscBounds(double x, double y) const {
  const double r = options_.robot_radius;
  const CellIndex lo = geometry_.WorldToCell(x - r, y + r);
  const CellIndex hi = geometry_.WorldToCell(x + r, y - r);
  return CellRect{lo.row, lo.col, hi.row - lo.row + 1, hi.col - lo.col + 1};
}

bool BevMap::InDisc(double x, double y, CellIndex cell) const {
  // A cell belongs to the footprint when its centre is inside the disc; the agent's own
  // cell always does, so a tiny radius still leaves a mark.
  const double r = options_.robot_radius;
  const double res = geometry_.resolution();
  const Eigen::Vector2d c = geometry_.CellCentre(cell);
  const double dx = c.x() - x, dy = c.y() - y;
  return dx * dx + dy * dy <= r * r + 0.5 * res * res;
}

void BevMap::StampDisc(double x, double y, uint8_t flags) {
  const CellRect rect = DiscBounds(x, y);
  disc_scratch_.assign(rect.area(), 0);
  for (int32_t i = 0; i < rect.rows; ++i) {
    for (int32_t j = 0; j < rect.cols; ++j) {
      if (InDisc(x, y, {rect.row0 + i, rect.col0 + j})) disc_scratch_[i * rect.cols + j] = flags;
    }
  }
  grid_.MergeOr(rect, disc_scratch_.data(), rect.cols);
}

void BevMap::UpdateAgent(const Pose3& body_pose) {
  const uint8_t flags =
      kTrajectory | (options_.footprint_marks_explored ? uint8_t{kExplored} : uint8_t{0});
  const Eigen::Vector3d to = body_pose.translation();
  if (!has_agent_) {
    anchor_ = geometry_.WorldToCell(to.x(), to.y());
    StampDisc(to.x(), to.y(), flags);
  } else {
    const Eigen::Vector3d from = agent_pose_.translation();
    const double length = (to - from).head<2>().norm();
    if (length <= options_.trajectory_max_gap) {
      // Stamp every half cell so the swept corridor has no gaps.
      const int steps =
          std::max(1, static_cast<int>(std::ceil(length / (0.5 * geometry_.resolution()))));
      for (int s = 1; s <= steps; ++s) {
        const Eigen::Vector3d p = from + (to - from) * (static_cast<double>(s) / steps);
        StampDisc(p.x(), p.y(), flags);
      }
    } else {
      StampDisc(to.x(), to.y(), flags);
    }
  }
  agent_pose_ = body_pose;
  has_agent_ = true;
}

CellRect BevMap::LocalWindow() const { return CenteredWindow(agent_cell(), options_.local_window); }

CellRect BevMap::GlobalWindow() const {
  const int32_t size = options_.global_window;
  const int32_t step = std::max(1, size / 6);
  CellIndex centre = anchor_;
  if (has_agent_) {
    const CellIndex a = agent_cell();
    const auto snap = [step](int32_t d) {
      return static_cast<int32_t>(std::lround(static_cast<double>(d) / step)) * step;
    };
    centre.row += snap(a.row - anchor_.row);
    centre.col += snap(a.col - anchor_.col);
  }
  return CenteredWindow(centre, size);
}

void BevMap::ReadLayer(const CellRect& rect, Layer layer, uint8_t* dst, std::size_t stride) const {
  if (layer == Layer::kFootprint) {
    for (int32_t i = 0; i < rect.rows; ++i) std::memset(dst + i * stride, 0, rect.cols);
    if (!has_agent_) return;
    const Eigen::Vector3d t = agent_pose_.translation();
    const CellRect disc = DiscBounds(t.x(), t.y());
    for (int32_t row = std::max(disc.row0, rect.row0);
         row < std::min(disc.row0 + disc.rows, rect.row0 + rect.rows); ++row) {
      for (int32_t col = std::max(disc.col0, rect.col0);
           col < std::min(disc.col0 + disc.cols, rect.col0 + rect.cols); ++col) {
        if (InDisc(t.x(), t.y(), {row, col}))
          dst[(row - rect.row0) * stride + (col - rect.col0)] = 255;
      }
    }
    return;
  }
  grid_.Read(rect, dst, stride);
  const uint8_t bit = layer == Layer::kOccupancy  ? kOccupied
                      : layer == Layer::kExplored ? kExplored
                                                  : kTrajectory;
  for (int32_t i = 0; i < rect.rows; ++i) {
    uint8_t* row = dst + i * stride;
    for (int32_t j = 0; j < rect.cols; ++j) row[j] = (row[j] & bit) ? 255 : 0;
  }
}

}  // namespace intentnav::map
