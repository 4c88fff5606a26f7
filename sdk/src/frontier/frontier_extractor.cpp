#include "intentnav/frontier/frontier_extractor.h"

#include <algorithm>
#include <cmath>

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

  // Work only on the allocated part of the window (+1 cell of unknown around it): frontiers
  // live in explored space, and explored space lives in allocated tiles.
  CellRect bounds;
  if (!map.grid().AllocatedBounds(&bounds)) return Status::Ok();
  bounds = CellRect{bounds.row0 - 1, bounds.col0 - 1, bounds.rows + 2, bounds.cols + 2};
  const CellRect roi = Intersect(window, bounds);
  if (roi.area() == 0) return Status::Ok();

  flags_.create(roi.rows, roi.cols, CV_8UC1);
  map.ReadFlags(roi, flags_.data, flags_.step);
  explored_.create(roi.rows, roi.cols, CV_8UC1);
  occupied_.create(roi.rows, roi.cols, CV_8UC1);
  for (int r = 0; r < roi.rows; ++r) {
    const uint8_t* f = flags_.ptr<uint8_t>(r);
    uint8_t* e = explored_.ptr<uint8_t>(r);
    uint8_t* o = occupied_.ptr<uint8_t>(r);
    for (int c = 0; c < roi.cols; ++c) {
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
  for (int r = 0; r < roi.rows; ++r) {
    const uint8_t* e = explored_.ptr<uint8_t>(r);
    const uint8_t* o = occupied_.ptr<uint8_t>(r);
    uint8_t* f = free_.ptr<uint8_t>(r);
    for (int c = 0; c < roi.cols; ++c) f[c] = e[c] & ~o[c];
  }

  // Seed: the agent cell, or the nearest free cell within seed_search_radius.
  const CellIndex agent = map.agent_cell();
  const int ar = agent.row - roi.row0, ac = agent.col - roi.col0;
  const int search = static_cast<int>(std::ceil(options_.seed_search_radius / res));
  int best_d2 = INT32_MAX;
  cv::Point seed(-1, -1);
  for (int dr = -search; dr <= search; ++dr) {
    for (int dc = -search; dc <= search; ++dc) {
      const int r = ar + dr, c = ac + dc, d2 = dr * dr + dc * dc;
      if (r < 0 || c < 0 || r >= roi.rows || c >= roi.cols || d2 > search * search) continue;
      // Scan order makes ties deterministic (first in row-major order wins).
      if (d2 < best_d2 && free_.at<uint8_t>(r, c)) {
        best_d2 = d2;
        seed = cv::Point(c, r);
      }
    }
  }
  if (seed.x < 0) return Status::Ok();

  // Robot-connected explored free component (4-connected: no diagonal squeeze past walls).
  cv::Rect comp_box;
  cv::floodFill(free_, seed, cv::Scalar(128), &comp_box, cv::Scalar(0), cv::Scalar(0), 4);
  comp_box = cv::Rect(comp_box.x - 1, comp_box.y - 1, comp_box.width + 2, comp_box.height + 2) &
             cv::Rect(0, 0, roi.cols, roi.rows);
  const cv::Mat comp = free_(comp_box) == 128;
  // Frontier cells: component cells with an unexplored 4-neighbour (outside the roi counts
  // as unexplored).
  cv::Mat unknown = explored_(comp_box) == 0;
  cv::dilate(unknown, unknown, cross_kernel_, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
             cv::Scalar(255));
  cv::bitwise_and(comp, unknown, frontier_);

  // Drop cells at the window border and near the robot.
  const int margin = std::max(0, options_.border_margin);
  const int w_r0 = window.row0 - roi.row0 - comp_box.y, w_c0 = window.col0 - roi.col0 - comp_box.x;
  for (int r = 0; r < frontier_.rows; ++r) {
    uint8_t* row = frontier_.ptr<uint8_t>(r);
    const int wr = r - w_r0;
    const bool row_at_border = wr < margin || wr >= window.rows - margin;
    for (int c = 0; c < frontier_.cols; ++c) {
      const int wc = c - w_c0;
      if (row_at_border || wc < margin || wc >= window.cols - margin) row[c] = 0;
    }
  }
  const int near = static_cast<int>(std::ceil(options_.min_robot_distance / res));
  const double near2 = std::pow(options_.min_robot_distance / res, 2);
  for (int dr = -near; dr <= near; ++dr) {
    for (int dc = -near; dc <= near; ++dc) {
      const int r = ar - comp_box.y + dr, c = ac - comp_box.x + dc;
      if (r < 0 || c < 0 || r >= frontier_.rows || c >= frontier_.cols) continue;
      if (dr * dr + dc * dc < near2) frontier_.at<uint8_t>(r, c) = 0;
    }
  }

  // Group frontier cells into 8-connected components by a breadth-first walk over the
  // (sparse) frontier cells only; visited cells are cleared in frontier_.
  const int row_off = roi.row0 + comp_box.y, col_off = roi.col0 + comp_box.x;
  cv::findNonZero(frontier_, nonzero_);
  std::vector<Frontier> found;
  for (const cv::Point& start : nonzero_) {
    if (!frontier_.at<uint8_t>(start)) continue;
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
    if (static_cast<int32_t>(queue_.size()) < options_.min_cells) continue;
    Frontier f;
    f.size = static_cast<uint32_t>(queue_.size());
    double cy = 0.0, cx = 0.0;
    f.cells.reserve(queue_.size());
    for (const cv::Point& p : queue_) {
      f.cells.push_back(CellIndex{p.y + row_off, p.x + col_off});
      cy += p.y + row_off;
      cx += p.x + col_off;
    }
    cy /= queue_.size();
    cx /= queue_.size();
    // Representative: the frontier cell nearest the centroid, so it is on the frontier and
    // in the robot's component (a centroid can fall in unknown space or a wall). Ties go to
    // the first cell in row-major order.
    std::sort(f.cells.begin(), f.cells.end(), [](const CellIndex& a, const CellIndex& b) {
      return a.row != b.row ? a.row < b.row : a.col < b.col;
    });
    double best = 1e300;
    for (const CellIndex& cell : f.cells) {
      const double d = (cell.row - cy) * (cell.row - cy) + (cell.col - cx) * (cell.col - cx);
      if (d < best) {
        best = d;
        f.cell = cell;
      }
    }
    f.position = map.geometry().CellCentre(f.cell);
    found.push_back(std::move(f));
  }

  // Largest first; merge representatives within merge_distance into the larger frontier.
  auto larger = [](const Frontier& a, const Frontier& b) {
    if (a.size != b.size) return a.size > b.size;
    if (a.cell.row != b.cell.row) return a.cell.row < b.cell.row;
    return a.cell.col < b.cell.col;
  };
  std::sort(found.begin(), found.end(), larger);
  const double merge2 = options_.merge_distance * options_.merge_distance;
  for (Frontier& f : found) {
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
  std::stable_sort(out->begin(), out->end(), larger);
  if (static_cast<int32_t>(out->size()) > options_.max_count)
    out->resize(std::max(0, options_.max_count));
  for (Frontier& f : *out) {
    std::sort(f.cells.begin(), f.cells.end(), [](const CellIndex& a, const CellIndex& b) {
      return a.row != b.row ? a.row < b.row : a.col < b.col;
    });
  }
  return Status::Ok();
}

}  // namespace intentnav::frontier
