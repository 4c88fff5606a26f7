// Shared by the reliability tests: a navigator on the analytic room-with-corridor scene fed
// with small (160 x 120) rendered depth and flat RGB frames, so the fault-injection and
// ThreadSanitizer runs stay fast; selectors that misbehave on purpose; map snapshots.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "intentnav/runtime/navigator.h"
#include "support/test_scenes.h"

namespace intentnav::reliability {

constexpr int kW = 160, kH = 120;

inline map::PinholeIntrinsics SmallIntrinsics() {
  return map::IntrinsicsFromHfov(kW, kH, testing::kHfov);
}

// Options for fast decisions: no panoramic sweep (the first Update decides).
inline runtime::NavigatorOptions FastOptions() {
  runtime::NavigatorOptions o;
  o.selection.sweep_angle = 0.0;
  return o;
}

class Rig {
 public:
  explicit Rig(const runtime::NavigatorOptions& o = FastOptions())
      : scene_(testing::RoomWithCorridor()) {
    const Status s = runtime::Navigator::Create(o, &nav_);
    EXPECT_TRUE(s.ok()) << s.message();
  }
  runtime::Navigator& nav() { return *nav_; }
  std::unique_ptr<runtime::Navigator>& owned() { return nav_; }
  double now() const { return t_; }
  void set_now(double t) { t_ = t; }

  // Renders depth at `body` (exact camera pose) into `depth`.
  void Render(const Pose3& body, std::vector<float>* depth) const {
    scene_.RenderDepth(testing::CameraPose(body), SmallIntrinsics(), kW, kH, 10.0, depth);
  }

  runtime::DepthFrame Depth(double stamp, const Pose3& body) {
    Render(body, &depth_);
    runtime::DepthFrame f;
    f.stamp = stamp;
    f.image = {depth_.data(), kW, kH, 0, map::DepthEncoding::kFloat32Metres};
    f.intrinsics = SmallIntrinsics();
    f.has_camera_pose = true;
    f.camera_pose = testing::CameraPose(body);
    return f;
  }

  runtime::RgbFrame Rgb(double stamp) {
    rgb_.assign(static_cast<std::size_t>(kW) * kH * 3, 100);
    runtime::RgbFrame r;
    r.stamp = stamp;
    r.data = rgb_.data();
    r.width = kW;
    r.height = kH;
    return r;
  }

  // Pose, depth, RGB and an empty detection list at (x, y, yaw), 0.25 s after the last.
  void Observe(double x, double y, double yaw) {
    t_ += 0.25;
    const Pose3 body = testing::BodyPose(x, y, yaw);
    ASSERT_TRUE(nav_->PushPose(t_, body).ok());
    const Status d = nav_->PushDepth(Depth(t_, body));
    ASSERT_TRUE(d.ok()) << d.message();
    ASSERT_TRUE(nav_->PushRgb(Rgb(t_)).ok());
    const Status s = nav_->PushDetections(t_, {});
    ASSERT_TRUE(s.ok() || s.code() == StatusCode::kNotReady) << s.message();
  }

  // Looks around at (x, y) in four headings (the corridor is east), without the sweep.
  void LookAround(double x = 0.0, double y = 0.0) {
    for (int k = 0; k < 4; ++k) Observe(x, y, k * M_PI / 2.0);
    Observe(x, y, 0.0);
  }

  // Update, wait for the selector, update again (deterministic offline use).
  Status Step(runtime::UpdateResult* r, double wait = 10.0) {
    Status s = nav_->Update(t_, r);
    if (!s.ok()) return s;
    (void)nav_->WaitForDecision(wait);
    return nav_->Update(t_, r);
  }

 private:
  sim::BoxScene scene_;
  std::unique_ptr<runtime::Navigator> nav_;
  double t_ = 0.0;
  std::vector<float> depth_;
  std::vector<uint8_t> rgb_;
};

// All four layers of the global window, for bit-exact comparisons.
struct MapSnapshot {
  map::CellRect rect{};
  std::vector<uint8_t> layers[4];
  bool operator==(const MapSnapshot& o) const {
    if (rect.row0 != o.rect.row0 || rect.col0 != o.rect.col0 || rect.rows != o.rect.rows ||
        rect.cols != o.rect.cols)
      return false;
    for (int i = 0; i < 4; ++i)
      if (layers[i] != o.layers[i]) return false;
    return true;
  }
  std::size_t Count(map::Layer l) const {
    std::size_t n = 0;
    for (uint8_t v : layers[static_cast<int>(l)]) n += v != 0;
    return n;
  }
};

inline MapSnapshot Snapshot(const runtime::Navigator& nav) {
  MapSnapshot m;
  EXPECT_TRUE(nav.Window(runtime::MapWindow::kGlobal, &m.rect).ok());
  for (int i = 0; i < 4; ++i) {
    m.layers[i].assign(m.rect.area(), 0);
    EXPECT_TRUE(nav.ReadLayer(runtime::MapWindow::kGlobal, static_cast<map::Layer>(i),
                              m.layers[i].data(), static_cast<std::size_t>(m.rect.cols))
                    .ok());
  }
  return m;
}

// A gate a hanging selector blocks on until the test opens it (or 20 s pass).
struct Gate {
  std::mutex m;
  std::condition_variable cv;
  bool open = false;
  void Open() {
    {
      std::lock_guard<std::mutex> l(m);
      open = true;
    }
    cv.notify_all();
  }
  void Wait() {
    std::unique_lock<std::mutex> l(m);
    cv.wait_for(l, std::chrono::seconds(20), [&] { return open; });
  }
};

enum class Fault {
  kNone,          // answers one-hot on the last candidate
  kThrow,         // throws std::runtime_error
  kError,         // returns an error status
  kWrongCount,    // one probability too many
  kNaN,           // NaN probabilities
  kInf,           // an infinite probability
  kNegative,      // a negative entry (still summing to 1)
  kNotNormalised  // sums to 0.5
};

inline const char* FaultName(Fault f) {
  switch (f) {
    case Fault::kNone:
      return "none";
    case Fault::kThrow:
      return "throw";
    case Fault::kError:
      return "error";
    case Fault::kWrongCount:
      return "wrong_count";
    case Fault::kNaN:
      return "nan";
    case Fault::kInf:
      return "inf";
    case Fault::kNegative:
      return "negative";
    case Fault::kNotNormalised:
      return "not_normalised";
  }
  return "?";
}

// A plug-in selector with a configurable fault; optionally blocks on a gate first (a hang).
class FaultySelector : public policy::Selector {
 public:
  explicit FaultySelector(Fault fault, std::shared_ptr<Gate> gate = nullptr,
                          std::shared_ptr<std::atomic<bool>> destroyed = nullptr)
      : fault_(fault), gate_(std::move(gate)), destroyed_(std::move(destroyed)) {}
  ~FaultySelector() override {
    if (destroyed_) destroyed_->store(true);
  }
  const char* name() const override { return "faulty"; }
  Status Select(const policy::SelectorInput& in, std::vector<double>* p) override {
    calls.fetch_add(1);
    if (gate_) gate_->Wait();
    const std::size_t n = in.candidates.size();
    p->assign(n, 0.0);
    switch (fault_) {
      case Fault::kNone:
        (*p)[n - 1] = 1.0;
        break;
      case Fault::kThrow:
        throw std::runtime_error("model crashed");
      case Fault::kError:
        return Status(StatusCode::kInternal, "model offline");
      case Fault::kWrongCount:
        p->assign(n + 1, 1.0 / static_cast<double>(n + 1));
        break;
      case Fault::kNaN:
        p->assign(n, std::nan(""));
        break;
      case Fault::kInf:
        (*p)[0] = INFINITY;
        break;
      case Fault::kNegative:
        p->assign(n, 0.0);
        (*p)[0] = 2.0;
        (*p)[n - 1] = -1.0;
        if (n == 1) (*p)[0] = -1.0;
        break;
      case Fault::kNotNormalised:
        (*p)[0] = 0.5;
        break;
    }
    return Status::Ok();
  }
  std::atomic<int> calls{0};

 private:
  Fault fault_;
  std::shared_ptr<Gate> gate_;
  std::shared_ptr<std::atomic<bool>> destroyed_;
};

// Index of the candidate with the smallest geodesic distance (the nearest baseline's pick).
inline int NearestIndex(const runtime::DecisionRecord& d) {
  int best = -1;
  double best_g = INFINITY;
  for (std::size_t i = 0; i < d.candidates.size(); ++i) {
    if (d.candidates[i].geodesic < best_g) {
      best_g = d.candidates[i].geodesic;
      best = static_cast<int>(i);
    }
  }
  return best;
}

// Polls `pred` for up to `seconds` of wall time.
template <typename Pred>
bool Eventually(Pred pred, double seconds = 20.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

}  // namespace intentnav::reliability
