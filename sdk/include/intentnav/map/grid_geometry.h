// Grid conventions shared by every map consumer. Cell (row, col): col grows with world x,
// row grows as world y decreases, so images are north-up and atan2(-drow, dcol) is a
// world bearing. Cell indices are global and unbounded (int32 covers +-107 000 km).
#pragma once

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace intentnav::map {

struct CellIndex {
  int32_t row = 0;
  int32_t col = 0;
  bool operator==(const CellIndex& o) const { return row == o.row && col == o.col; }
  bool operator!=(const CellIndex& o) const { return !(*this == o); }
};

// Axis-aligned block of cells; (row0, col0) is the top-left (north-west) cell.
struct CellRect {
  int32_t row0 = 0;
  int32_t col0 = 0;
  int32_t rows = 0;
  int32_t cols = 0;
  bool Contains(CellIndex c) const {
    return c.row >= row0 && c.row < row0 + rows && c.col >= col0 && c.col < col0 + cols;
  }
  std::size_t area() const { return static_cast<std::size_t>(rows) * cols; }
};

// Square window of `size` cells whose centre cell is `centre` (size/2 cells above and left).
inline CellRect CenteredWindow(CellIndex centre, int32_t size) {
  return CellRect{centre.row - size / 2, centre.col - size / 2, size, size};
}

class GridGeometry {
 public:
  explicit GridGeometry(double resolution = 0.05) : resolution_(resolution) {}
  double resolution() const { return resolution_; }

  CellIndex WorldToCell(double x, double y) const {
    return CellIndex{static_cast<int32_t>(std::floor(-y / resolution_)),
                     static_cast<int32_t>(std::floor(x / resolution_))};
  }
  Eigen::Vector2d CellCentre(CellIndex c) const {
    return Eigen::Vector2d((c.col + 0.5) * resolution_, -(c.row + 0.5) * resolution_);
  }
  // World (x, y) of the outer north-west corner of a window.
  Eigen::Vector2d WindowCorner(const CellRect& r) const {
    return Eigen::Vector2d(r.col0 * resolution_, -r.row0 * resolution_);
  }

 private:
  double resolution_;
};

}  // namespace intentnav::map
