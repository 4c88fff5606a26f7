// Where the navigator puts a verified target, on frames rendered like Habitat's: depth
// clipped to [0.5, 5.0] m, so that whatever is farther reads 5.0 m.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "intentnav/runtime/navigator.h"
#include "intentnav/sim/world/scene_renderer.h"
#include "support/test_scenes.h"

namespace intentnav::runtime {
namespace {

// A chair on an open floor 8 m east of the origin (instance 5).
class ChairAhead {
 public:
  ChairAhead() {
    scene_.AddBox({8.0, -0.3, 0.0}, {8.6, 0.3, 0.9}, "chair");
    look_.resize(1);
    look_[0].instance_id = 5;
    look_[0].category_id = 1;
    look_[0].painted_by_room = false;
    EXPECT_TRUE(Navigator::Create(NavigatorOptions{}, &nav_).ok());
    EXPECT_TRUE(nav_->SetGoal("chair").ok());
  }
  Eigen::Vector2d chair() const { return {8.3, 0.0}; }
  Navigator& nav() { return *nav_; }

  // Pose, depth (Habitat clip), RGB and the chair's detection from the instance image,
  // looking east from (x, 0).
  void Observe(double x) {
    t_ += 0.25;
    const Pose3 body = testing::BodyPose(x, 0.0, 0.0);
    ASSERT_TRUE(nav_->PushPose(t_, body).ok());
    sim::SceneRenderer r(scene_, look_);
    sim::RenderedFrame f;
    r.Render(testing::CameraPose(body), testing::DefaultIntrinsics(), 640, 480,
             sim::DepthClip{0.5, 5.0}, &f);
    DepthFrame d;
    d.stamp = t_;
    d.image = {f.depth.data(), 640, 480, 0, map::DepthEncoding::kFloat32Metres};
    d.intrinsics = testing::DefaultIntrinsics();
    d.has_camera_pose = true;
    d.camera_pose = testing::CameraPose(body);
    ASSERT_TRUE(nav_->PushDepth(d).ok());
    RgbFrame rgb;
    rgb.stamp = t_;
    rgb.data = f.rgb.data();
    rgb.width = 640;
    rgb.height = 480;
    ASSERT_TRUE(nav_->PushRgb(rgb).ok());
    target::Detection det;
    det.label = "chair";
    det.confidence = 0.9;
    det.x0 = 640, det.y0 = 480, det.x1 = 0, det.y1 = 0;
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u)
        if (f.instance[v * 640 + u] == 5) {
          det.x0 = std::min(det.x0, u), det.y0 = std::min(det.y0, v);
          det.x1 = std::max(det.x1, u + 1), det.y1 = std::max(det.y1, v + 1);
        }
    ASSERT_LT(det.x0, det.x1) << "the chair is not in view";
    det.mask.assign(static_cast<std::size_t>(det.x1 - det.x0) * (det.y1 - det.y0), 0);
    for (int v = det.y0; v < det.y1; ++v)
      for (int u = det.x0; u < det.x1; ++u)
        det.mask[static_cast<std::size_t>(v - det.y0) * (det.x1 - det.x0) + (u - det.x0)] =
            f.instance[v * 640 + u] == 5;
    const Status s = nav_->PushDetections(t_, {det});
    ASSERT_TRUE(s.ok()) << s.message();
  }

 private:
  sim::BoxScene scene_;
  std::vector<sim::BoxAppearance> look_;
  std::unique_ptr<Navigator> nav_;
  double t_ = 0.0;
};

TEST(TargetLocalisation, DepthAtTheSensorsClipIsNotTheTargetsDistance) {
  // 8 m away every chair pixel reads the 5.0 m clip: localised there, the target would sit
  // 3 m short of the chair. Depth beyond depth.max_range localises nothing.
  ChairAhead w;
  for (int i = 0; i < 4; ++i) w.Observe(0.0);
  const std::optional<target::TargetHypothesis> far = w.nav().target();
  if (far.has_value()) {
    EXPECT_LT((far->object.head<2>() - w.chair()).norm(), 0.5) << "localised at the clip";
  }
  // From 4 m the depth is real: the target is accepted where the chair is.
  for (int i = 0; i < 4; ++i) w.Observe(4.0);
  const std::optional<target::TargetHypothesis> near = w.nav().target();
  ASSERT_TRUE(near.has_value());
  EXPECT_LT((near->object.head<2>() - w.chair()).norm(), 0.4);
}

}  // namespace
}  // namespace intentnav::runtime
