#include "intentnav/frontier/frontier_extractor.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "intentnav/map/cell_flags.h"

namespace intentnav::frontier {
namespace {

using map::CellIndex;
using map::CellRect;

CellRect Intersect(const CellRect& a, const CellRect& b) {
  const int32_t r0 = std::max(a.row0, b.row0), c0 = std::max(a.col0, b.col0);
  const int32_t r1 = std::min(a.row0 + a.rows, b.row0 + b.rows);
  const int32_t c1 = std::min(a.col0 + a.cols, b.col0 + b.cols);
  return CellRect{r0, c0, std::max(0, r1 - r0), std::max(0, c1 - c0)};
}

// Row-major order: the order of Frontier::cells, and of ties between equally good cells.
bool RowMajor(const CellIndex& a, const CellIndex& b) {
  return a.row != b.row ? a.row < b.row : a.col < b.col;
}

// Largest first, ties by representative row, then column: the order the policy sees.
bool Larger(const Frontier& a, const Frontier& b) {
  if (a.size != b.size) return a.size > b.size;
  if (a.cell.row != b.cell.row) return a.cell.row < b.cell.row;
  return a.cell.col < b.cell.col;
}

// Frontiers live in explored space, and explored space lives in allocated tiles, so only the
// allocated part of the window (+1 cell of unknown around it) is worth reading.
bool WorkingRegion(const map::BevMap& map, const CellRect& window, CellRect* roi) {
  CellRect bounds;
  if (!map.grid().AllocatedBounds(&bounds)) return false;
  bounds = CellRect{bounds.row0 - 1, bounds.col0 - 1, bounds.rows + 2, bounds.cols + 2};
  *roi = Intersect(window, bounds);
  return roi->area() != 0;
}

// A frontier of the grouped cells (global indices), with a representative that is on the
// frontier and in the robot's component (a centroid can fall in unknown space or a wall).
Frontier MakeFrontier(const map::BevMap& map, const std::vector<cv::Point>& cells, int row_off,
                      int col_off) {
  Frontier f;
  f.size = static_cast<uint32_t>(cells.size());
  double cy = 0.0, cx = 0.0;
  f.cells.reserve(cells.size());
  for (const cv::Point& p : cells) {
    f.cells.push_back(CellIndex{p.y + row_off, p.x + col_off});
    cy += p.y + row_off;
    cx += p.x + col_off;
  }
  cy /= cells.size();
  cx /= cells.size();
  // Representative: the frontier cell nearest the centroid. Ties go to the first cell in
  // row-major order.
  std::sort(f.cells.begin(), f.cells.end(), RowMajor);
  double best = 1e300;
  for (const CellIndex& cell : f.cells) {
    const double d = (cell.row - cy) * (cell.row - cy) + (cell.col - cx) * (cell.col - cx);
    if (d < best) {
      best = d;
      f.cell = cell;
    }
  }
  f.position = map.geometry().CellCentre(f.cell);
  return f;
}

}  // namespace

FrontierExtractor::FrontierExtractor(const FrontierOptions& options) : options_(options) {
  cross_kernel_ = cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3));
}

Status FrontierExtractor::Extract(const map::BevMap& map, const CellRect& window,
                                  std::vector<Frontier>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "frontier output is NULL");
  out->clear();
  if (!map.has_agent()) return Status(StatusCode::kNotReady, "no agent pose on the map yet");
  if (window.rows <= 0 || window.cols <= 0) {
    return Status(StatusCode::kInvalidArgument, "frontier window is empty");
  }
  const double res = map.geometry().resolution();
  CellRect roi;
  if (!WorkingRegion(map, window, &roi)) return Status::Ok();
  BuildFreeMask(map, roi, res);
  const CellIndex agent_cell = map.agent_cell();
  const cv::Point agent(agent_cell.col - roi.col0, agent_cell.row - roi.row0);
  cv::Point seed;
  if (!FindSeed(agent, res, &seed)) return Status::Ok();
  const cv::Rect comp_box = MarkComponentFrontier(seed);
  DropWindowBorder(window, roi, comp_box);
  DropNearRobot(agent, comp_box, res);
  std::vector<Frontier> found =
      GroupFrontierCells(map, roi.row0 + comp_box.y, roi.col0 + comp_box.x);
  MergeAndRank(&found, out);
  return Status::Ok();
}

// Free space is explored and not (dilated) occupied: the closing fills single-cell holes,
// the dilation removes corner artifacts where walls meet.
void FrontierExtractor::BuildFreeMask(const map::BevMap& map, const CellRect& roi, double res) {
  flags_.create(roi.rows, roi.cols, CV_8UC1);
  map.ReadFlags(roi, flags_.data, flags_.step);
  explored_.create(roi.rows, roi.cols, CV_8UC1);
  occupied_.create(roi.rows, roi.cols, CV_8UC1);
  // Loop bounds in locals: a byte store may alias roi.cols, which would keep the compiler
  // from vectorising these per-cell loops.
  const int rows = roi.rows, cols = roi.cols;
  for (int r = 0; r < rows; ++r) {
    const uint8_t* f = flags_.ptr<uint8_t>(r);
    uint8_t* e = explored_.ptr<uint8_t>(r);
    uint8_t* o = occupied_.ptr<uint8_t>(r);
    for (int c = 0; c < cols; ++c) {
      e[c] = (f[c] & map::kExplored) ? 255 : 0;
      o[c] = (f[c] & map::kOccupied) ? 255 : 0;
    }
  }
  if (options_.close_explored) {
    cv::morphologyEx(explored_, explored_, cv::MORPH_CLOSE, cross_kernel_, cv::Point(-1, -1), 1,
                     cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  const int dil = static_cast<int>(std::lround(options_.obstacle_dilation / res));
  if (dil > 0) {
    if (dilate_kernel_.rows != 2 * dil + 1) {
      dilate_kernel_ =
          cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * dil + 1, 2 * dil + 1));
    }
    cv::dilate(occupied_, occupied_, dilate_kernel_);
  }
  free_.create(roi.rows, roi.cols, CV_8UC1);
  for (int r = 0; r < rows; ++r) {
    const uint8_t* e = explored_.ptr<uint8_t>(r);
    const uint8_t* o = occupied_.ptr<uint8_t>(r);
    uint8_t* f = free_.ptr<uint8_t>(r);
    for (int c = 0; c < cols; ++c) f[c] = e[c] & ~o[c];
  }
}

// The flood fill needs a free start: the agent cell, or when that is not free (inside a
// dilated obstacle, say) the nearest free cell within seed_search_radius.
bool FrontierExtractor::FindSeed(const cv::Point& agent, double res, cv::Point* seed) const {
  const int search = static_cast<int>(std::ceil(options_.seed_search_radius / res));
  int best_d2 = INT32_MAX;
  *seed = cv::Point(-1, -1);
  for (int dr = -search; dr <= search; ++dr) {
    for (int dc = -search; dc <= search; ++dc) {
      const int r = agent.y + dr, c = agent.x + dc, d2 = dr * dr + dc * dc;
      if (r < 0 || c < 0 || r >= free_.rows || c >= free_.cols || d2 > search * search) continue;
      // Scan order makes ties deterministic (first in row-major order wins).
      if (d2 < best_d2 && free_.at<uint8_t>(r, c)) {
        best_d2 = d2;
        *seed = cv::Point(c, r);
      }
    }
  }
  return seed->x >= 0;
}

// Only frontiers the robot can reach count: frontier_ gets the cells of the robot-connected
// free component (4-connected: no diagonal squeeze past walls) with an unexplored
// 4-neighbour (outside the roi counts as unexplored). Returns the component's box (+1 cell),
// the frame of frontier_.
cv::Rect FrontierExtractor::MarkComponentFrontier(const cv::Point& seed) {
  cv::Rect comp_box;
  cv::floodFill(free_, seed, cv::Scalar(128), &comp_box, cv::Scalar(0), cv::Scalar(0), 4);
  comp_box = cv::Rect(comp_box.x - 1, comp_box.y - 1, comp_box.width + 2, comp_box.height + 2) &
             cv::Rect(0, 0, free_.cols, free_.rows);
  // One pass instead of masks, a dilation and an AND: a cell is a frontier cell when it is
  // in the component (128) and it or a 4-neighbour is unexplored; cells outside comp_box
  // count as unexplored (the dilation's constant border).
  const int rows = comp_box.height, cols = comp_box.width;
  frontier_.create(rows, cols, CV_8UC1);
  // Scratch: this row's unknown flags with a border cell (unknown) on each side, so the
  // loop has no edge cases, then a row of zeros that stands for the rows outside the box.
  unknown_row_.assign(2 * static_cast<std::size_t>(cols) + 2, 0);
  uint8_t* here = unknown_row_.data() + 1;
  here[-1] = here[cols] = 1;
  const uint8_t* outside = here + cols + 1;
  for (int r = 0; r < rows; ++r) {
    const uint8_t* comp = free_.ptr<uint8_t>(comp_box.y + r) + comp_box.x;
    const uint8_t* mid = explored_.ptr<uint8_t>(comp_box.y + r) + comp_box.x;
    const uint8_t* up = r > 0 ? mid - explored_.step : outside;
    const uint8_t* down = r + 1 < rows ? mid + explored_.step : outside;
    uint8_t* out = frontier_.ptr<uint8_t>(r);
    for (int c = 0; c < cols; ++c) here[c] = mid[c] == 0;
    for (int c = 0; c < cols; ++c) {
      const uint8_t unknown = here[c - 1] | here[c] | here[c + 1] | (up[c] == 0) | (down[c] == 0);
      out[c] = ((comp[c] == 128) & unknown) ? 255 : 0;
    }
  }
  return comp_box;
}

// The window's edge is not a real boundary of the explored space: cells there would be
// frontiers of the crop, not of the map.
void FrontierExtractor::DropWindowBorder(const CellRect& window, const CellRect& roi,
                                         const cv::Rect& comp_box) {
  const int margin = std::max(0, options_.border_margin);
  const int w_r0 = window.row0 - roi.row0 - comp_box.y, w_c0 = window.col0 - roi.col0 - comp_box.x;
  // Inside the window less the margin, in frontier_ coordinates: [r_lo, r_hi) x [c_lo, c_hi).
  const int rows = frontier_.rows, cols = frontier_.cols;
  const int r_lo = std::clamp(w_r0 + margin, 0, rows),
            r_hi = std::clamp(w_r0 + window.rows - margin, r_lo, rows);
  const int c_lo = std::clamp(w_c0 + margin, 0, cols),
            c_hi = std::clamp(w_c0 + window.cols - margin, c_lo, cols);
  for (int r = 0; r < rows; ++r) {
    uint8_t* row = frontier_.ptr<uint8_t>(r);
    if (r < r_lo || r >= r_hi) {
      std::memset(row, 0, cols);
    } else {
      std::memset(row, 0, c_lo);
      std::memset(row + c_hi, 0, cols - c_hi);
    }
  }
}

// Unknown cells right around the robot are its own blind spot, not a place to go.
void FrontierExtractor::DropNearRobot(const cv::Point& agent, const cv::Rect& comp_box,
                                      double res) {
  const int near = static_cast<int>(std::ceil(options_.min_robot_distance / res));
  const double near2 = std::pow(options_.min_robot_distance / res, 2);
  for (int dr = -near; dr <= near; ++dr) {
    for (int dc = -near; dc <= near; ++dc) {
      const int r = agent.y - comp_box.y + dr, c = agent.x - comp_box.x + dc;
      if (r < 0 || c < 0 || r >= frontier_.rows || c >= frontier_.cols) continue;
      if (dr * dr + dc * dc < near2) frontier_.at<uint8_t>(r, c) = 0;
    }
  }
}

// One frontier per 8-connected group of at least min_cells cells, by a breadth-first walk
// over the (sparse) frontier cells only; visited cells are cleared in frontier_. The offsets
// turn frontier_ cells into global indices.
std::vector<Frontier> FrontierExtractor::GroupFrontierCells(const map::BevMap& map, int row_off,
                                                            int col_off) {
  std::vector<Frontier> found;
  // Starts in row-major order, as a list of the non-zero cells taken before the walks would
  // give (a walk only clears cells); runs of zeros are skipped eight cells at a time.
  const int cols = frontier_.cols;
  for (int r = 0; r < frontier_.rows; ++r) {
    const uint8_t* row = frontier_.ptr<uint8_t>(r);
    for (int c = 0; c < cols; ++c) {
      if (c + 8 <= cols) {
        uint64_t word;
        std::memcpy(&word, row + c, sizeof(word));
        if (word == 0) {
          c += 7;
          continue;
        }
      }
      if (!row[c]) continue;
      Walk(cv::Point(c, r), map, row_off, col_off, &found);
    }
  }
  return found;
}

// Breadth-first walk of the 8-connected group of `start`, clearing its cells; a group of at
// least min_cells cells becomes a frontier.
void FrontierExtractor::Walk(const cv::Point& start, const map::BevMap& map, int row_off,
                             int col_off, std::vector<Frontier>* found) {
  frontier_.at<uint8_t>(start) = 0;
  queue_.clear();
  queue_.push_back(start);
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const cv::Point p = queue_[head];
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const cv::Point q(p.x + dc, p.y + dr);
        if (q.x < 0 || q.y < 0 || q.x >= frontier_.cols || q.y >= frontier_.rows) continue;
        uint8_t& v = frontier_.at<uint8_t>(q);
        if (v) {
          v = 0;
          queue_.push_back(q);
        }
      }
    }
  }
  if (static_cast<int32_t>(queue_.size()) < options_.min_cells) return;
  found->push_back(MakeFrontier(map, queue_, row_off, col_off));
}

// Groups split by an obstacle or a gap are one place to go: representatives within
// merge_distance merge into the larger frontier, and at most max_count (the candidate IDs)
// are kept, largest first.
void FrontierExtractor::MergeAndRank(std::vector<Frontier>* found,
                                     std::vector<Frontier>* out) const {
  std::sort(found->begin(), found->end(), Larger);
  const double merge2 = options_.merge_distance * options_.merge_distance;
  for (Frontier& f : *found) {
    Frontier* into = nullptr;
    for (Frontier& kept : *out) {
      if ((kept.position - f.position).squaredNorm() < merge2) {
        into = &kept;
        break;
      }
    }
    if (into) {
      into->cells.insert(into->cells.end(), f.cells.begin(), f.cells.end());
      into->size += f.size;
    } else {
      out->push_back(std::move(f));
    }
  }
  std::stable_sort(out->begin(), out->end(), Larger);
  if (static_cast<int32_t>(out->size()) > options_.max_count)
    out->resize(std::max(0, options_.max_count));
  for (Frontier& f : *out) std::sort(f.cells.begin(), f.cells.end(), RowMajor);
}

}  // namespace intentnav::frontier
