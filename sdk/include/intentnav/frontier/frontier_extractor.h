// Frontier extraction (paper appendices A and D): boundary cells between the robot's
// explored free space and unexplored space, filtered and grouped into at most 32 frontiers
// with a reachable representative point each.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "intentnav/core/status.h"
#include "intentnav/map/bev_map.h"
#include "intentnav/map/grid_geometry.h"

namespace intentnav::frontier {

struct FrontierOptions {
  double obstacle_dilation = 0.10;  // m; obstacles grown before masking (corner artifacts)
  bool close_explored = true;       // 3x3 closing fills single-cell holes in the explored layer
  int32_t min_cells = 8;            // smaller components are noise
  double min_robot_distance = 0.7;  // m; frontier cells nearer to the agent are dropped
  double merge_distance = 1.0;      // m; representatives closer than this are one frontier
  int32_t max_count = 32;           // candidate IDs available to the policy
  int32_t border_margin = 2;        // cells; frontier cells this close to the window edge drop
  double seed_search_radius = 0.5;  // m; when the agent cell is not free, nearest free cell
};

struct Frontier {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // world (x, y) of the representative
  map::CellIndex cell;                                 // representative cell (global index)
  uint32_t size = 0;                                   // frontier cells
  std::vector<map::CellIndex> cells;                   // global indices, row-major order
};

class FrontierExtractor {
 public:
  explicit FrontierExtractor(const FrontierOptions& options = {});
  const FrontierOptions& options() const { return options_; }

  // Frontiers of `window`, largest first (ties by representative row, then column).
  // Needs an agent pose on the map; an empty result is not an error.
  Status Extract(const map::BevMap& map, const map::CellRect& window, std::vector<Frontier>* out);

 private:
  // The stages of Extract, in order; each works on the buffers below (roi-relative cells).
  void BuildFreeMask(const map::BevMap& map, const map::CellRect& roi, double res);
  bool FindSeed(const cv::Point& agent, double res, cv::Point* seed) const;
  cv::Rect MarkComponentFrontier(const cv::Point& seed);
  void DropWindowBorder(const map::CellRect& window, const map::CellRect& roi,
                        const cv::Rect& comp_box);
  void DropNearRobot(const cv::Point& agent, const cv::Rect& comp_box, double res);
  std::vector<Frontier> GroupFrontierCells(const map::BevMap& map, int row_off, int col_off);
  void Walk(const cv::Point& start, const map::BevMap& map, int row_off, int col_off,
            std::vector<Frontier>* found);
  void MergeAndRank(std::vector<Frontier>* found, std::vector<Frontier>* out) const;

  FrontierOptions options_;
  cv::Mat flags_, explored_, occupied_, free_, frontier_;
  std::vector<cv::Point> queue_;
  std::vector<uint8_t> unknown_row_;  // MarkComponentFrontier: one row, with a border cell
  cv::Mat dilate_kernel_, cross_kernel_;
};

}  // namespace intentnav::frontier
