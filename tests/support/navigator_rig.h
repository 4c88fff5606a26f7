// The navigator tests' rig: the analytic room-with-corridor scene (a 6 x 6 m room whose east
// wall has a 1.2 m doorway onto a corridor, a chair in the north-west corner), a Navigator
// fed rendered depth, a flat RGB frame and, when asked, the chair's detection; and selectors
// with fixed or garbage answers.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "intentnav/runtime/navigator.h"
#include "support/test_scenes.h"

namespace intentnav::testing {

using runtime::DecisionRecord;
using runtime::DepthFrame;
using runtime::Navigator;
using runtime::NavigatorOptions;
using runtime::NavState;
using runtime::RgbFrame;
using runtime::UpdateResult;

inline const Eigen::Vector3d kChairMin(-2.6, 1.9, 0.0), kChairMax(-2.0, 2.5, 0.9);

inline sim::BoxScene Scene() {
  sim::BoxScene s = testing::RoomWithCorridor();
  s.AddBox(kChairMin, kChairMax, "chair");
  return s;
}

class Rig {
 public:
  explicit Rig(NavigatorOptions o = {}) : scene_(Scene()) {
    EXPECT_TRUE(Navigator::Create(o, &nav_).ok());
  }
  Navigator& nav() { return *nav_; }
  double now() const { return t_; }

  // One observation at (x, y, yaw): pose, depth, RGB (a flat colour) and, when asked, the
  // chair's detection computed from the rendered depth (pixels within its box's range).
  void Observe(double x, double y, double yaw, bool detect_chair = false,
               const cv::Vec3b& colour = {90, 120, 150}) {
    t_ += 0.25;
    const Pose3 body = BodyPose(x, y, yaw);
    ASSERT_TRUE(nav_->PushPose(t_, body).ok());
    const Pose3 cam = CameraPose(body);
    scene_.RenderDepth(cam, DefaultIntrinsics(), 640, 480, 10.0, &depth_);
    DepthFrame f;
    f.stamp = t_;
    f.image = {depth_.data(), 640, 480, 0, map::DepthEncoding::kFloat32Metres};
    f.intrinsics = DefaultIntrinsics();
    f.has_camera_pose = true;
    f.camera_pose = cam;
    ASSERT_TRUE(nav_->PushDepth(f).ok());
    rgb_.create(480, 640, CV_8UC3);
    rgb_.setTo(colour);
    RgbFrame r;
    r.stamp = t_;
    r.data = rgb_.data;
    r.width = 640;
    r.height = 480;
    ASSERT_TRUE(nav_->PushRgb(r).ok());
    std::vector<target::Detection> dets;
    if (detect_chair) {
      target::Detection d;
      if (ChairDetection(cam, &d)) dets.push_back(d);
    }
    const Status s = nav_->PushDetections(t_, dets);
    if (s.code() != StatusCode::kNotReady) {
      ASSERT_TRUE(s.ok()) << s.message();
    }
  }

  // Update, wait for the selector, update again (deterministic offline use).
  UpdateResult Step() {
    UpdateResult r;
    EXPECT_TRUE(nav_->Update(t_, &r).ok());
    EXPECT_TRUE(nav_->WaitForDecision(5.0).ok());
    Status s = nav_->Update(t_, &r);
    EXPECT_TRUE(s.ok()) << s.message();
    return r;
  }

  // SetGoal and the 12-step sweep at (x, y); returns the state after each turn.
  std::vector<NavState> Sweep(double x, double y, const std::string& goal = "chair") {
    EXPECT_TRUE(nav_->SetGoal(goal).ok());
    std::vector<NavState> states;
    for (int k = 0; k <= 12; ++k) {
      Observe(x, y, k * M_PI / 6.0);
      states.push_back(Step().state);
    }
    return states;
  }

 private:
  bool ChairDetection(const Pose3& cam, target::Detection* d) const {
    const map::PinholeIntrinsics k = DefaultIntrinsics();
    int u0 = 640, v0 = 480, u1 = -1, v1 = -1;
    const Pose3 inv = cam.inverse();
    double zmin = 1e9, zmax = 0;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d p((i & 1) ? kChairMax.x() : kChairMin.x(),
                              (i & 2) ? kChairMax.y() : kChairMin.y(),
                              (i & 4) ? kChairMax.z() : kChairMin.z());
      const Eigen::Vector3d c = inv * p;
      if (c.z() <= 0.1) return false;
      zmin = std::min(zmin, c.z());
      zmax = std::max(zmax, c.z());
      const int u = static_cast<int>(k.fx * c.x() / c.z() + k.cx);
      const int v = static_cast<int>(k.fy * c.y() / c.z() + k.cy);
      u0 = std::min(u0, u), v0 = std::min(v0, v), u1 = std::max(u1, u + 1),
      v1 = std::max(v1, v + 1);
    }
    u0 = std::max(u0, 0), v0 = std::max(v0, 0), u1 = std::min(u1, 640), v1 = std::min(v1, 480);
    if (u1 - u0 < 5 || v1 - v0 < 5) return false;
    d->label = "chair";
    d->confidence = 0.9;
    d->x0 = u0, d->y0 = v0, d->x1 = u1, d->y1 = v1;
    d->mask.assign(static_cast<std::size_t>(u1 - u0) * (v1 - v0), 0);
    for (int v = v0; v < v1; ++v)
      for (int u = u0; u < u1; ++u) {
        const float z = depth_[static_cast<std::size_t>(v) * 640 + u];
        d->mask[static_cast<std::size_t>(v - v0) * (u1 - u0) + (u - u0)] =
            z > 0 && z >= zmin - 0.05 && z <= zmax + 0.05;
      }
    return true;
  }

  sim::BoxScene scene_;
  std::unique_ptr<Navigator> nav_;
  double t_ = 0.0;
  std::vector<float> depth_;
  cv::Mat rgb_;
};

// A selector that always picks the candidate at `index` (from the end when negative).
class FixedSelector : public policy::Selector {
 public:
  explicit FixedSelector(int index) : index_(index) {}
  const char* name() const override { return "fixed"; }
  bool wants_images() const override { return true; }
  Status Select(const policy::SelectorInput& in, std::vector<double>* p) override {
    seen = in;
    const int n = static_cast<int>(in.candidates.size());
    p->assign(static_cast<std::size_t>(n), 0.0);
    (*p)[static_cast<std::size_t>(index_ < 0 ? n + index_ : std::min(index_, n - 1))] = 1.0;
    return Status::Ok();
  }
  policy::SelectorInput seen;

 private:
  int index_;
};

class GarbageSelector : public policy::Selector {
 public:
  explicit GarbageSelector(bool throws) : throws_(throws) {}
  const char* name() const override { return "garbage"; }
  Status Select(const policy::SelectorInput& in, std::vector<double>* p) override {
    if (throws_) throw std::runtime_error("model crashed");
    p->assign(in.candidates.size(), std::nan(""));
    return Status::Ok();
  }

 private:
  bool throws_;
};

// Sweeps at the origin and returns the first decision (its only candidate: the corridor's end).
inline DecisionRecord FirstCorridorDecision(Rig* rig) {
  rig->Sweep(0.0, 0.0);
  UpdateResult r;
  EXPECT_TRUE(rig->nav().Update(rig->now(), &r).ok());
  DecisionRecord d;
  EXPECT_TRUE(rig->nav().LastDecision(&d).ok());
  return d;
}

}  // namespace intentnav::testing
