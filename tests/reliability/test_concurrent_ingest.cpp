// Concurrent ingest (meant for ThreadSanitizer): sensor threads push poses, depth,
// RGB and detections while another thread updates and queries, with a plug-in selector on the
// worker thread (and, in one variant, hanging now and then so the watchdog abandons workers
// under load). Through the C++ API and through the C API with a C selector plug-in.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "intentnav/intentnav.h"
#include "reliability/reliability_rig.h"

namespace intentnav::reliability {
namespace {

constexpr double kTick = 0.05;       // s of robot time per pose
constexpr int kYaws = 24;            // depth renders cached per heading
constexpr double kRunSeconds = 2.0;  // wall time of each run, at least
// A run goes on past kRunSeconds until it has seen two decisions, for at most this long:
// under ThreadSanitizer and CI load one decision can take most of kRunSeconds.
constexpr double kMaxRunSeconds = 30.0;

// Whether a run that started at `start` and has seen `decisions` goes on.
bool KeepRunning(std::chrono::steady_clock::time_point start, std::size_t decisions) {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s < kRunSeconds || (decisions < 2 && s < kMaxRunSeconds);
}

double YawAt(int64_t tick) { return static_cast<double>(tick % kYaws) * (2.0 * M_PI / kYaws); }

// Errors a racing producer may legitimately get; anything else fails the test.
bool Expected(StatusCode c) {
  return c == StatusCode::kOk || c == StatusCode::kPoseUnavailable || c == StatusCode::kNotReady;
}

struct ErrorLog {
  std::mutex m;
  std::vector<std::string> errors;
  void Check(const char* who, const Status& s) {
    if (Expected(s.code())) return;
    std::lock_guard<std::mutex> l(m);
    errors.push_back(std::string(who) + ": " + StatusCodeName(s.code()) + " " + s.message());
  }
};

// A C++ plug-in: reads its input, picks the first candidate; hangs on every `hang_every`th
// call (sleeps far longer than the watchdog's timeout in robot time) when asked to.
class WorkingSelector : public policy::Selector {
 public:
  explicit WorkingSelector(int hang_every = 0) : hang_every_(hang_every) {}
  const char* name() const override { return "working"; }
  bool wants_images() const override { return true; }
  Status Select(const policy::SelectorInput& in, std::vector<double>* p) override {
    const int n = calls.fetch_add(1) + 1;
    std::size_t bytes = in.prompt.size() + static_cast<std::size_t>(in.bev.total());
    for (const cv::Mat& m : in.images) bytes += m.total();
    (void)bytes;
    if (hang_every_ > 0 && n % hang_every_ == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(800));
    }
    p->assign(in.candidates.size(), 0.0);
    (*p)[0] = 1.0;
    return Status::Ok();
  }
  std::atomic<int> calls{0};

 private:
  int hang_every_;
};

struct Renders {
  std::vector<std::vector<float>> depth;  // per heading
  Renders() {
    Rig rig;
    depth.resize(kYaws);
    for (int k = 0; k < kYaws; ++k) rig.Render(testing::BodyPose(0, 0, YawAt(k)), &depth[k]);
  }
};

const Renders& CachedRenders() {
  static const Renders r;
  return r;
}

// Runs the sensor, update and query threads on `nav` for kRunSeconds (see KeepRunning).
void RunConcurrently(runtime::Navigator* nav, ErrorLog* log, int* decisions) {
  const Renders& renders = CachedRenders();
  std::atomic<int64_t> published{-1};  // newest pose tick
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  threads.emplace_back([&] {  // poses: turning in place at the origin
    for (int64_t k = 0; !stop.load(); ++k) {
      log->Check("pose", nav->PushPose(k * kTick, testing::BodyPose(0, 0, YawAt(k))));
      published.store(k);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  threads.emplace_back([&] {  // depth at the newest pose
    int64_t last = -1;
    while (!stop.load()) {
      const int64_t k = published.load();
      if (k <= last) {
        std::this_thread::yield();
        continue;
      }
      last = k;
      runtime::DepthFrame f;
      f.stamp = k * kTick;
      const std::vector<float>& d = renders.depth[static_cast<std::size_t>(k % kYaws)];
      f.image = {d.data(), kW, kH, 0, map::DepthEncoding::kFloat32Metres};
      f.intrinsics = SmallIntrinsics();
      log->Check("depth", nav->PushDepth(f));
    }
  });
  threads.emplace_back([&] {  // RGB
    std::vector<uint8_t> rgb(static_cast<std::size_t>(kW) * kH * 3, 0);
    int64_t last = -1;
    while (!stop.load()) {
      const int64_t k = published.load();
      if (k <= last) {
        std::this_thread::yield();
        continue;
      }
      last = k;
      std::memset(rgb.data(), static_cast<int>(k % 200), rgb.size());
      runtime::RgbFrame f;
      f.stamp = k * kTick;
      f.data = rgb.data();
      f.width = kW;
      f.height = kH;
      log->Check("rgb", nav->PushRgb(f));
    }
  });
  threads.emplace_back([&] {  // detections: an unconfident box and empty frames
    int64_t last = -1;
    while (!stop.load()) {
      const int64_t k = published.load();
      if (k <= last) {
        std::this_thread::yield();
        continue;
      }
      last = k;
      std::vector<target::Detection> dets;
      if (k % 2 == 0) {
        target::Detection d;
        d.label = "chair";
        d.confidence = 0.35;
        d.x0 = 20, d.y0 = 20, d.x1 = 60, d.y1 = 80;
        dets.push_back(d);
      }
      log->Check("detections", nav->PushDetections(k * kTick, dets));
    }
  });
  std::atomic<int> queries{0};
  threads.emplace_back([&] {  // queries
    std::vector<uint8_t> layer;
    while (!stop.load()) {
      runtime::DecisionRecord d;
      log->Check("last_decision", nav->LastDecision(&d));
      map::CellRect rect;
      if (nav->Window(runtime::MapWindow::kLocal, &rect).ok()) {
        layer.resize(rect.area());
        log->Check("read_layer", nav->ReadLayer(runtime::MapWindow::kLocal, map::Layer::kExplored,
                                                layer.data(), static_cast<std::size_t>(rect.cols)));
      }
      std::vector<frontier::Frontier> f;
      log->Check("frontiers", nav->ExtractFrontiers(&f));
      cv::Mat bev;
      log->Check("render", nav->RenderBev(true, &bev));
      (void)nav->Latency();
      (void)nav->selector_stats();
      (void)nav->memory_bytes();
      queries.fetch_add(1);
    }
  });
  // This thread: Update on the robot clock, and now and then a forced decision.
  const auto start = std::chrono::steady_clock::now();
  uint64_t last_decision = 0;
  std::set<uint64_t> applied;
  int updates = 0;
  while (KeepRunning(start, applied.size())) {
    const int64_t k = published.load();
    if (k >= 0) {
      runtime::UpdateResult r;
      const Status s = nav->Update(k * kTick, &r);
      log->Check("update", s);
      if (s.ok() && r.decision != last_decision) {
        last_decision = r.decision;
        applied.insert(r.decision);
      }
      if (++updates % 25 == 0) log->Check("request", nav->RequestDecision(false));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
  }
  stop.store(true);
  for (std::thread& t : threads) t.join();
  EXPECT_GT(queries.load(), 0);
  *decisions = static_cast<int>(applied.size());
}

// The robot clock here runs about 25x faster than wall time, so the default watchdog
// (selection.timeout 2 s of robot time) would fire after ~80 ms of wall time whenever CI load
// delays the worker. These two tests are about races, not latency: no watchdog (timeout 0).
TEST(ConcurrentIngest, SensorThreadsUpdateAndQueriesWithAPluginSelectorRaceFree) {
  runtime::NavigatorOptions o = FastOptions();
  o.selection.timeout = 0.0;
  std::unique_ptr<runtime::Navigator> nav;
  ASSERT_TRUE(runtime::Navigator::Create(o, &nav).ok());
  auto sel = std::make_unique<WorkingSelector>();
  WorkingSelector* raw = sel.get();
  ASSERT_TRUE(nav->SetSelector(std::move(sel)).ok());
  ASSERT_TRUE(nav->SetGoal("chair").ok());
  ErrorLog log;
  int decisions = 0;
  RunConcurrently(nav.get(), &log, &decisions);
  for (const std::string& e : log.errors) ADD_FAILURE() << e;
  EXPECT_GE(decisions, 2);
  EXPECT_GE(raw->calls.load(), 2);
  const runtime::SelectorStats st = nav->selector_stats();
  EXPECT_EQ(st.errors + st.invalid + st.timeouts, 0u);
  EXPECT_GE(st.answered, 2u);
}

TEST(ConcurrentIngest, HangingSelectorIsAbandonedUnderLoadWithoutRaces) {
  // Every second selection sleeps 800 ms of wall time while the robot clock runs about 20x
  // faster (kTick per ~2 ms, slower under load), so the watchdog (0.5 s robot time) abandons
  // it.
  runtime::NavigatorOptions o = FastOptions();
  o.selection.timeout = 0.5;
  o.selection.fallback = "nearest";
  std::unique_ptr<runtime::Navigator> nav;
  ASSERT_TRUE(runtime::Navigator::Create(o, &nav).ok());
  ASSERT_TRUE(nav->SetSelector(std::make_unique<WorkingSelector>(2)).ok());
  ASSERT_TRUE(nav->SetGoal("chair").ok());
  ErrorLog log;
  int decisions = 0;
  RunConcurrently(nav.get(), &log, &decisions);
  for (const std::string& e : log.errors) ADD_FAILURE() << e;
  EXPECT_GE(decisions, 2);
  const runtime::SelectorStats st = nav->selector_stats();
  EXPECT_GE(st.timeouts, 1u);
  EXPECT_EQ(st.timeouts, st.fallbacks);
  nav.reset();  // destruction with a worker possibly asleep: bounded by the timeout
}

// ---- the same through the C API, with a C selector plug-in ----

struct CPluginState {
  std::atomic<int> calls{0};
};

intentnav_status CSelect(const intentnav_selector_request* req, double* p, void* user) {
  static_cast<CPluginState*>(user)->calls.fetch_add(1);
  for (size_t i = 0; i < req->candidate_count; ++i) p[i] = i == 0 ? 1.0 : 0.0;
  return INTENTNAV_OK;
}

TEST(ConcurrentIngest, CApiSensorThreadsAndACSelectorPluginRaceFree) {
  intentnav_navigator* nav = nullptr;
  ASSERT_EQ(intentnav_navigator_create("selection:\n  sweep_angle: 0\n  timeout: 0\n",
                                       INTENTNAV_API_VERSION, &nav),
            INTENTNAV_OK);
  static CPluginState state;  // outlives any worker
  intentnav_selector_plugin plugin{};
  plugin.struct_size = sizeof plugin;
  plugin.name = "c_first";
  plugin.select = CSelect;
  plugin.user_data = &state;
  ASSERT_EQ(intentnav_navigator_set_selector(nav, &plugin), INTENTNAV_OK);
  ASSERT_EQ(intentnav_navigator_set_goal(nav, "chair"), INTENTNAV_OK);
  const Renders& renders = CachedRenders();
  const map::PinholeIntrinsics k = SmallIntrinsics();
  std::atomic<int64_t> published{-1};
  std::atomic<bool> stop{false};
  std::atomic<int> unexpected{0};
  const auto check = [&](intentnav_status s) {
    if (s != INTENTNAV_OK && s != INTENTNAV_ERROR_POSE_UNAVAILABLE &&
        s != INTENTNAV_ERROR_NOT_READY) {
      unexpected.fetch_add(1);
    }
  };
  std::thread poses([&] {
    for (int64_t t = 0; !stop.load(); ++t) {
      const double yaw = YawAt(t);
      intentnav_pose p{};
      p.struct_size = sizeof p;
      p.stamp = t * kTick;
      p.orientation[0] = std::cos(yaw / 2);
      p.orientation[3] = std::sin(yaw / 2);
      check(intentnav_navigator_push_pose(nav, &p));
      published.store(t);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  std::thread depth([&] {
    int64_t last = -1;
    while (!stop.load()) {
      const int64_t t = published.load();
      if (t <= last) {
        std::this_thread::yield();
        continue;
      }
      last = t;
      const std::vector<float>& d = renders.depth[static_cast<std::size_t>(t % kYaws)];
      intentnav_depth_frame f{};
      f.struct_size = sizeof f;
      f.stamp = t * kTick;
      f.data = d.data();
      f.width = kW;
      f.height = kH;
      f.encoding = INTENTNAV_DEPTH_FLOAT32_M;
      f.fx = k.fx, f.fy = k.fy, f.cx = k.cx, f.cy = k.cy;
      check(intentnav_navigator_push_depth(nav, &f));
    }
  });
  std::thread query([&] {
    std::vector<uint8_t> buf(1344 * 1344);
    while (!stop.load()) {
      intentnav_decision_info info{};
      info.struct_size = sizeof info;
      check(intentnav_navigator_get_decision(nav, &info));
      check(intentnav_navigator_read_layer(nav, 1, 1, buf.data(), buf.size(), 1344));
      size_t n = 0;
      check(intentnav_navigator_update_frontiers(nav, &n));
    }
  });
  const auto start = std::chrono::steady_clock::now();
  std::set<uint64_t> decisions;
  // A requested decision is answered by a new waypoint or, once the room is fully seen (when
  // the first decision came late, under TSan and load), by EXHAUSTED: either completes the
  // request cycle this test drives.
  bool exhausted = false;
  while (KeepRunning(start, decisions.size() + (exhausted ? 1 : 0))) {
    const int64_t t = published.load();
    if (t >= 0) {
      intentnav_update_result r{};
      r.struct_size = sizeof r;
      const intentnav_status s = intentnav_navigator_update(nav, t * kTick, &r);
      check(s);
      if (s == INTENTNAV_OK && r.decision != 0) decisions.insert(r.decision);
      if (s == INTENTNAV_OK && !decisions.empty() && r.state == INTENTNAV_STATE_EXHAUSTED)
        exhausted = true;
      if (decisions.size() % 2 == 1) check(intentnav_navigator_request_decision(nav, 0));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
  }
  stop.store(true);
  poses.join();
  depth.join();
  query.join();
  intentnav_navigator_destroy(nav);
  EXPECT_EQ(unexpected.load(), 0);
  EXPECT_GE(decisions.size() + (exhausted ? 1 : 0), 2u);
  EXPECT_GE(state.calls.load(), 1);
  EXPECT_TRUE(exhausted || state.calls.load() >= 2);
}

}  // namespace
}  // namespace intentnav::reliability
