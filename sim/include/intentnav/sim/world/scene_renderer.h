// RGB, z-depth and semantic rendering of a 2.5-D box scene by ray casting, with correct
// occlusion, floor and ceiling. A level camera (the paper's fixed horizontal camera) takes
// the fast path: one 2-D ray per image column collects the boxes it crosses, then every
// pixel of the column intersects that short list analytically. Any other camera pose is
// rendered per pixel (slower, same result).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "intentnav/core/pose.h"
#include "intentnav/map/depth_image.h"
#include "intentnav/sim/world/box_scene.h"

namespace intentnav::sim {

enum class Pattern : uint8_t { kPlain = 0, kTiles = 1, kPlanks = 2, kCarpet = 3, kStripes = 4 };

struct Material {
  std::array<uint8_t, 3> rgb{180, 180, 180};
  Pattern pattern = Pattern::kPlain;
  float scale = 0.3f;  // m, period of the pattern
};

// What the renderer needs to know about each box of the scene (same order as boxes()).
struct BoxAppearance {
  Material material;
  int32_t instance_id = 0;      // 0 = structure (walls), > 0 = object instance
  int32_t category_id = 0;      // 0 = none; objects use their category index + 1
  bool painted_by_room = true;  // walls take the wall material of the region they face
};

// Coarse raster of regions (rooms): floor and wall materials per region. A wall face takes
// the wall material of the region in front of it, as a painted room would.
struct RegionMap {
  double resolution = 0.1;            // m per raster cell
  double x0 = 0.0, y0 = 0.0;          // world position of raster cell (0, 0)'s lower-left corner
  int32_t width = 0, height = 0;      // raster cells along x and y
  std::vector<int16_t> region;        // width * height, row r is y in [y0 + r res, ...), -1 outside
  std::vector<Material> floor, wall;  // per region
  Material default_floor{{150, 140, 130}, Pattern::kPlain, 0.3f};
  Material default_wall{{200, 200, 195}, Pattern::kPlain, 0.3f};
  Material ceiling{{235, 235, 230}, Pattern::kPlain, 0.3f};
  int16_t RegionAt(double x, double y) const;
};

struct RenderedFrame {
  int32_t width = 0, height = 0;
  std::vector<uint8_t> rgb;       // width * height * 3, row-major, R G B
  std::vector<float> depth;       // z-depth in metres; clipped to [min_depth, max_depth]
  std::vector<int32_t> instance;  // instance id per pixel (0: structure, floor, ceiling)
  std::vector<int32_t> category;  // category id per pixel (0: none)
};

struct DepthClip {
  double min_depth = 0.5;  // Habitat ObjectNav: depth clipped to [0.5, 5.0] m
  double max_depth = 5.0;
};

class SceneRenderer {
 public:
  // `appearance` may be empty (defaults for every box) or one entry per box.
  SceneRenderer(const BoxScene& scene, std::vector<BoxAppearance> appearance = {},
                RegionMap regions = {});

  // camera_pose: world <- optical frame.
  void Render(const Pose3& camera_pose, const map::PinholeIntrinsics& k, int32_t width,
              int32_t height, const DepthClip& clip, RenderedFrame* out);

  const BoxScene& scene() const { return scene_; }

 private:
  struct Segment {
    float r_in, r_out;  // horizontal distances along the column ray
    int32_t box;
    uint8_t face;  // entry face: 0 = x side, 1 = y side
  };
  void BuildGrid();
  void CollectSegments(double ox, double oy, double dx, double dy, int32_t stamp);
  struct Resolved;
  struct WallCache {
    int32_t box = -1;
    const Resolved* material = nullptr;
  };
  void Shade(int32_t box, int face_kind, float x, float y, float z, float dx, float dy,
             WallCache* cache, uint8_t* rgb) const;
  void RenderGeneric(const Pose3& camera_pose, const map::PinholeIntrinsics& k,
                     const DepthClip& clip, RenderedFrame* out) const;

  // Materials with the pattern period inverted once, looked up per pixel.
  struct Resolved {
    std::array<uint8_t, 3> rgb;
    Pattern pattern;
    float inv_scale;
  };
  static Resolved Resolve(const Material& m);
  const Resolved& RegionMaterial(const std::vector<Resolved>& per_region, const Resolved& fallback,
                                 float x, float y) const;

  const BoxScene& scene_;
  std::vector<BoxAppearance> appearance_;
  RegionMap regions_;
  std::vector<Resolved> box_material_, floor_material_, wall_material_;
  Resolved default_floor_, default_wall_, ceiling_;
  float region_inv_res_ = 10.0f;
  // Uniform 2-D grid over the scene with the boxes overlapping each cell.
  double grid_x0_ = 0, grid_y0_ = 0, grid_cell_ = 0.5;
  int32_t grid_w_ = 0, grid_h_ = 0;
  std::vector<std::vector<int32_t>> grid_;
  std::vector<int32_t> seen_;  // per box: the column stamp that last collected it
  int32_t stamp_ = 0;
  std::vector<Segment> segments_;
  std::vector<std::vector<Segment>> column_segments_;
  struct ColumnHit {
    float r;       // horizontal range of the nearest surface on this row
    int16_t kind;  // face kind, -1 for none
    int32_t box;   // -1 for floor / ceiling
  };
  std::vector<ColumnHit> column_hits_;  // kBlock columns x height rows
};

}  // namespace intentnav::sim
