// RGB-D map update, paper algorithm 1: clean depth, back-project with the intrinsics,
// transform to the world, classify by height band, mark explored / occupied cells, then
// fill the near-field blind region in 3-degree bearing bins.
#pragma once

#include <vector>

#include "intentnav/core/pose.h"
#include "intentnav/core/status.h"
#include "intentnav/map/bev_map.h"
#include "intentnav/map/depth_image.h"
#include "intentnav/map/depth_preprocessing.h"
#include "intentnav/map/height_bands.h"

namespace intentnav::map {

struct NearFieldOptions {
  bool enabled = true;
  double bin_width = 3.0 * M_PI / 180.0;  // rad
  double max_range = 2.0;                 // m from the agent
};

struct DepthIntegratorOptions {
  DepthFilterOptions filter;
  HeightBands bands;
  NearFieldOptions near_field;
};

struct DepthIntegrationStats {
  std::size_t valid_pixels = 0;  // after filtering and completion
  std::size_t floor_points = 0;
  std::size_t obstacle_points = 0;
  std::size_t near_field_bins = 0;  // bins whose ray was filled
};

class DepthIntegrator {
 public:
  explicit DepthIntegrator(const DepthIntegratorOptions& options = {});

  // camera_pose: world <- optical frame. agent_pose: world <- body (near-field origin).
  Status Integrate(const DepthImageView& image, const PinholeIntrinsics& intrinsics,
                   const Pose3& camera_pose, const Pose3& agent_pose, BevMap* map,
                   DepthIntegrationStats* stats = nullptr);

 private:
  void FillNearField(const CellRect& rect, CellIndex agent, double camera_yaw, double left,
                     double right, double resolution, DepthIntegrationStats* stats);

  DepthIntegratorOptions options_;
  DepthPreprocessor preprocessor_;
  std::vector<float> depth_;
  std::vector<float> column_dir_;
  std::vector<uint8_t> window_;
  std::vector<int32_t> pixel_cell_;  // one image row: window cell of each pixel
  std::vector<uint8_t> pixel_flag_;  // one image row: flags each pixel ORs into its cell
  struct BinHit {
    int32_t dist2;
    CellIndex cell;
  };
  std::vector<BinHit> bins_;
};

}  // namespace intentnav::map
