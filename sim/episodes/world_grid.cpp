#include "intentnav/sim/episodes/world_grid.h"

#include <algorithm>
#include <cmath>

namespace intentnav::sim {

bool WorldGrid::Navigable(double x, double y) const {
  const map::GridGeometry g(navigable.resolution);
  const map::CellIndex c = g.WorldToCell(x, y);
  if (!navigable.window.Contains(c)) return false;
  const auto& w = navigable.window;
  return navigable.cells[static_cast<std::size_t>(c.row - w.row0) * w.cols + (c.col - w.col0)] != 0;
}

Status BuildWorldGrid(const BoxScene& scene, const Eigen::Vector2d& min, const Eigen::Vector2d& max,
                      const AgentBody& body, WorldGrid* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "world grid output is NULL");
  if (!(min.array() < max.array()).all() || !min.allFinite() || !max.allFinite()) {
    return Status(StatusCode::kInvalidArgument, "world grid bounds are empty or not finite");
  }
  const double res = 0.05, rim = 1.0;
  const map::GridGeometry g(res);
  const map::CellIndex lo = g.WorldToCell(min.x() - rim, max.y() + rim);
  const map::CellIndex hi = g.WorldToCell(max.x() + rim, min.y() - rim);
  planning::GridMask occ;
  occ.resolution = res;
  occ.window = map::CellRect{lo.row, lo.col, hi.row - lo.row + 1, hi.col - lo.col + 1};
  occ.cells.assign(occ.window.area(), 0);
  auto set = [&](int32_t row, int32_t col) {
    if (occ.window.Contains({row, col})) {
      occ.cells[static_cast<std::size_t>(row - occ.window.row0) * occ.window.cols +
                (col - occ.window.col0)] = 255;
    }
  };
  for (const Box& b : scene.boxes()) {
    if (b.min.z() >= body.height) continue;
    // Cells whose centre lies inside the footprint, and at least the cell of its centre
    // (thin table legs are thinner than a cell).
    const map::CellIndex a = g.WorldToCell(b.min.x(), b.max.y());
    const map::CellIndex z = g.WorldToCell(b.max.x(), b.min.y());
    bool any = false;
    for (int32_t r = a.row; r <= z.row; ++r) {
      for (int32_t c = a.col; c <= z.col; ++c) {
        const Eigen::Vector2d p = g.CellCentre({r, c});
        if (p.x() >= b.min.x() && p.x() <= b.max.x() && p.y() >= b.min.y() && p.y() <= b.max.y()) {
          set(r, c);
          any = true;
        }
      }
    }
    if (!any) {
      const map::CellIndex c =
          g.WorldToCell(0.5 * (b.min.x() + b.max.x()), 0.5 * (b.min.y() + b.max.y()));
      set(c.row, c.col);
    }
  }
  // The rim outside the scene bounds is blocked, so the outside never connects.
  const map::CellIndex in_lo = g.WorldToCell(min.x(), max.y());
  const map::CellIndex in_hi = g.WorldToCell(max.x(), min.y());
  for (int32_t r = occ.window.row0; r < occ.window.row0 + occ.window.rows; ++r) {
    for (int32_t c = occ.window.col0; c < occ.window.col0 + occ.window.cols; ++c) {
      if (r < in_lo.row || r > in_hi.row || c < in_lo.col || c > in_hi.col) set(r, c);
    }
  }
  out->occupancy = occ;
  return planning::NavigableFromOccupancy(occ, body.radius, &out->navigable);
}

}  // namespace intentnav::sim
