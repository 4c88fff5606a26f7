#include "intentnav/runtime/navigator.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <random>
#include <string>

#include <opencv2/imgproc.hpp>

#include "intentnav/config/echo.h"
#include "intentnav/config/yaml_config.h"
#include "intentnav/core/log.h"
#include "intentnav/planning/footprint_checker.h"
#include "intentnav/planning/grid_planner.h"
#include "intentnav/render/bev_renderer.h"
#include "intentnav/target/lidar_target_locator.h"

namespace intentnav::runtime {

namespace {

// Cell indices are int32; 1e6 m keeps every window computation far from overflow.
constexpr double kMaxAbsPosition = 1e6;
// A camera is mounted on the robot: farther than this from the body is a caller error.
constexpr double kMaxCameraOffset = 50.0;
// A blacklisted frontier suppresses frontiers within this distance for the episode.
constexpr double kBlacklistRadius = 0.75;
// Bump-marked cells remembered for recovery (45 per mark at the default radius).
constexpr std::size_t kMaxBumpCells = 1u << 16;
// A target the robot cannot reach now (the follower gave up on it) is held back from the
// candidates this long, so the selector explores, the map grows, and the target is offered
// again; without it the selector re-picks the same unreachable target at every decision.
constexpr double kTargetHoldSeconds = 10.0;
constexpr int32_t kMaxImageSide = 16384;
// Planned poses this close to the agent are not footprint-checked (it already stands there).
constexpr double kStartSlack = 0.3;  // m

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

Status CheckPosition(const Pose3& pose, const char* what) {
  if (pose.translation().cwiseAbs().maxCoeff() > kMaxAbsPosition) {
    return Status(StatusCode::kInvalidArgument,
                  std::string(what) + " is farther than 1e6 m from the origin");
  }
  return Status::Ok();
}

// A stream's next stamp: finite, not before the previous one, not a jump far past it.
Status CheckFrameStamp(double stamp, bool has_last, double last, const char* sensor,
                       double max_jump, StampJumpGuard* guard) {
  if (!std::isfinite(stamp)) {
    return Status(StatusCode::kNonFinite, std::string(sensor) + " stamp is not finite");
  }
  if (has_last && stamp < last) {
    return Status(StatusCode::kTimeBackwards,
                  std::string(sensor) + " stamp " + std::to_string(stamp) +
                      " s is before the previous frame (" + std::to_string(last) + " s)");
  }
  if (has_last) INTENTNAV_RETURN_IF_ERROR(guard->Check(stamp, last, max_jump, sensor));
  guard->Accepted();
  return Status::Ok();
}

// Smallest rectangle holding both, in cells.
map::CellRect Union(const map::CellRect& a, const map::CellRect& b) {
  const int32_t r0 = std::min(a.row0, b.row0), c0 = std::min(a.col0, b.col0);
  const int32_t r1 = std::max(a.row0 + a.rows, b.row0 + b.rows);
  const int32_t c1 = std::max(a.col0 + a.cols, b.col0 + b.cols);
  return map::CellRect{r0, c0, r1 - r0, c1 - c0};
}

map::CellRect Intersect(const map::CellRect& a, const map::CellRect& b) {
  const int32_t r0 = std::max(a.row0, b.row0), c0 = std::max(a.col0, b.col0);
  const int32_t r1 = std::min(a.row0 + a.rows, b.row0 + b.rows);
  const int32_t c1 = std::min(a.col0 + a.cols, b.col0 + b.cols);
  return map::CellRect{r0, c0, std::max(0, r1 - r0), std::max(0, c1 - c0)};
}

map::CellRect Around(map::CellIndex c, int32_t margin) {
  return map::CellRect{c.row - margin, c.col - margin, 2 * margin + 1, 2 * margin + 1};
}

// ---- the selection worker ----
// One selection handed to the worker. The input is shared (read-only) with the navigator,
// which keeps it for the fallback baseline.
struct SelectionRequest {
  uint64_t id = 0, epoch = 0;
  std::shared_ptr<policy::Selector> selector;
  std::shared_ptr<const policy::SelectorInput> input;
};
struct SelectionResult {
  uint64_t id = 0, epoch = 0;
  Status status;
  std::vector<double> probabilities;
  double ms = 0.0;  // wall time of Select
};
// Counters a detached (abandoned) worker may still update after the navigator is gone.
struct WorkerCounters {
  std::atomic<uint64_t> late_answers{0};
  std::atomic<uint64_t> hung_workers{0};
};
// What one worker thread shares with the navigator: its own mutex, so a worker never takes
// the navigator's mutex and an abandoned one can outlive the navigator (shared_ptr).
struct WorkerChannel {
  std::mutex mutex;
  std::condition_variable work_cv, done_cv;
  std::optional<SelectionRequest> pending;
  std::optional<SelectionResult> done;
  bool busy = false;       // Select is running
  bool stop = false;       // exit when free; an answer then is discarded
  bool abandoned = false;  // given up while busy (timeout or destruction)
};

void WorkerLoop(const std::shared_ptr<WorkerChannel>& ch,
                const std::shared_ptr<WorkerCounters>& counters) {
  std::unique_lock<std::mutex> lock(ch->mutex);
  for (;;) {
    ch->work_cv.wait(lock, [&] { return ch->stop || ch->pending.has_value(); });
    if (ch->stop) break;
    SelectionRequest req = std::move(*ch->pending);
    ch->pending.reset();
    ch->busy = true;
    lock.unlock();
    SelectionResult res;
    res.id = req.id;
    res.epoch = req.epoch;
    const auto t0 = Clock::now();
    try {
      res.status = req.selector->Select(*req.input, &res.probabilities);
    } catch (const std::exception& e) {
      res.status = Status(StatusCode::kSelectorFailed, std::string("selector threw: ") + e.what());
    } catch (...) {
      res.status = Status(StatusCode::kSelectorFailed, "selector threw an unknown exception");
    }
    res.ms = MsSince(t0);
    req = SelectionRequest{};  // drop the selector and input outside the lock
    lock.lock();
    ch->busy = false;
    if (ch->abandoned) {
      counters->late_answers.fetch_add(1);
      counters->hung_workers.fetch_sub(1);
      ch->done_cv.notify_all();
      break;
    }
    if (!ch->stop) ch->done = std::move(res);
    ch->done_cv.notify_all();
  }
}

// Validates a selector's answer for n candidates: the failure, or Ok.
Status CheckAnswer(const SelectionResult& res, std::size_t n, const std::string& name) {
  if (!res.status.ok()) {
    return Status(StatusCode::kSelectorFailed,
                  "selector '" + name + "' failed: " + res.status.message());
  }
  if (res.probabilities.size() != n) {
    return Status(StatusCode::kSelectorFailed,
                  "selector '" + name + "' returned " + std::to_string(res.probabilities.size()) +
                      " probabilities for " + std::to_string(n) + " candidates");
  }
  double sum = 0.0;
  for (double v : res.probabilities) {
    if (!std::isfinite(v) || v < 0.0) {
      return Status(StatusCode::kSelectorFailed,
                    "selector '" + name + "' returned an invalid distribution: " +
                        (std::isfinite(v) ? "negative probability" : "probability is not finite"));
    }
    sum += v;
  }
  if (std::fabs(sum - 1.0) > 1e-6) {
    return Status(StatusCode::kSelectorFailed,
                  "selector '" + name +
                      "' returned an invalid distribution: probabilities do not sum to 1 (" +
                      std::to_string(sum) + ")");
  }
  return Status::Ok();
}

}  // namespace

const char* NavStateName(NavState s) {
  switch (s) {
    case NavState::kIdle:
      return "idle";
    case NavState::kSweeping:
      return "sweeping";
    case NavState::kDeciding:
      return "deciding";
    case NavState::kNavigating:
      return "navigating";
    case NavState::kStop:
      return "stop";
    case NavState::kExhausted:
      return "exhausted";
  }
  return "unknown";
}

struct Navigator::Impl {
  explicit Impl(const NavigatorOptions& o)
      : options(o),
        poses(o.pose_history),
        map(o.map),
        depth(o.depth),
        lidar(o.lidar),
        frontiers(o.frontier),
        memory(o.memory),
        verifier(o.target),
        scheduler(o.scheduler),
        planner(o.planner),
        footprint(o.footprint),
        rng(o.selection.seed) {
    camera_mount = OpticalFrameOf(o.camera_mount.ToPose());
    lidar_mount = o.lidar_mount.ToPose();
  }

  // ---- configuration and sensors ----
  NavigatorOptions options;
  PoseHistory poses;
  map::BevMap map;
  map::DepthIntegrator depth;
  map::LidarIntegrator lidar;
  frontier::FrontierExtractor frontiers;
  Pose3 camera_mount;  // body <- optical
  Pose3 lidar_mount;   // body <- LiDAR
  bool has_depth = false, has_lidar = false, has_rgb = false;
  double last_depth_stamp = 0.0, last_lidar_stamp = 0.0, last_rgb_stamp = 0.0;
  // Far-future stamps of each stream and of Update's now (pose_history.max_time_jump).
  StampJumpGuard depth_jump, lidar_jump, rgb_jump, detection_jump, update_jump;
  double last_detection_stamp = 0.0;
  bool has_detections = false;

  // Latest RGB (RGB order) and the depth frame kept for target localisation.
  cv::Mat rgb;
  map::PinholeIntrinsics rgb_k;
  PanoramaReprojector panorama;
  int32_t panorama_w = 0, panorama_h = 0;
  std::vector<float> depth_m;
  int32_t depth_w = 0, depth_h = 0;
  map::PinholeIntrinsics depth_k;
  Pose3 depth_camera = Pose3::Identity();

  // ---- episode state ----
  std::string goal;
  bool map_dirty = true;
  std::vector<frontier::Frontier> current_frontiers;
  candidates::VisualMemory memory;
  target::TargetVerifier verifier;
  bool fresh_target = false;
  DecisionScheduler scheduler;
  bool sweeping = false;
  double swept = 0.0, sweep_last_yaw = 0.0;
  bool has_sweep_start = false;  // sweep_start is the first Update of the sweep
  double sweep_start = 0.0;
  bool force_decision = false;
  bool exhausted = false, stop_announced = false;
  std::vector<Eigen::Vector2d> blacklist;
  // Cells MarkCollision turned occupied (they were free or unknown before), oldest first, and
  // how many times this goal the navigator has forgotten them and the blacklist because no
  // candidate was reachable (selection.recoveries).
  std::deque<map::CellIndex> bump_cells;
  int recoveries = 0;
  bool hold_target_requested = false;  // set by RequestDecision(true) on the target
  double target_hold_until = -1.0;     // navigator time; the target is offered from then on
  std::deque<Eigen::Vector2d> trajectory;
  uint64_t epoch = 0;  // bumps on SetGoal/Reset so stale selections are discarded

  // ---- planning ----
  planning::GridPlanner planner;
  planning::FootprintChecker footprint;

  // ---- selection ----
  std::shared_ptr<policy::Selector> baseline, plugin;
  std::shared_ptr<policy::Selector> fallback;  // selection.fallback; null: none
  std::mt19937 rng;
  std::shared_ptr<WorkerChannel> channel;  // null until the worker runs (or after abandon)
  std::thread worker;
  std::shared_ptr<WorkerCounters> counters = std::make_shared<WorkerCounters>();
  // The selection in flight (queued or running): its decision, episode, request time and
  // selector; the input of the latest request is kept for the fallback.
  bool in_flight = false;
  uint64_t flight_id = 0, flight_epoch = 0;
  double flight_stamp = 0.0;
  std::string flight_selector;
  std::shared_ptr<const policy::SelectorInput> last_input;
  SelectorStats stats;
  bool has_update = false;
  double last_update = 0.0;  // navigator time of the latest Update (since SetGoal/Reset)
  uint64_t next_decision = 1;
  DecisionRecord last;  // the latest requested decision (probabilities once resolved)
  bool has_last = false;
  uint64_t followed = 0;           // decision whose waypoint is followed
  bool followed_fallback = false;  // ... made by the fallback
  WaypointCallback callback;

  LatencyStats latency;

  // ---- helpers (mutex held) ----
  Eigen::Vector2d Agent() const { return map.agent_pose().translation().head<2>(); }
  double AgentYaw() const { return YawOf(map.agent_pose()); }
  const map::GridGeometry& geometry() const { return map.geometry(); }

  map::CellRect FrontierWindow() const {
    return options.frontier_window == MapWindow::kLocal ? map.LocalWindow() : map.GlobalWindow();
  }

  void RecordTrajectory(const Eigen::Vector2d& p) {
    if (!trajectory.empty() &&
        (trajectory.back() - p).norm() < options.selection.trajectory_spacing)
      return;
    trajectory.push_back(p);
    while (trajectory.size() > options.selection.trajectory_points) trajectory.pop_front();
  }

  bool Blacklisted(const Eigen::Vector2d& p) const {
    for (const Eigen::Vector2d& b : blacklist)
      if ((b - p).norm() < kBlacklistRadius) return true;
    return false;
  }

  // Frontiers of the configured window; birth frames of new memory keys from the latest RGB.
  Status RefreshFrontiers() {
    if (!map_dirty) return Status::Ok();
    const auto t0 = Clock::now();
    std::vector<frontier::Frontier> f;
    INTENTNAV_RETURN_IF_ERROR(frontiers.Extract(map, FrontierWindow(), &f));
    f.erase(std::remove_if(f.begin(), f.end(),
                           [&](const frontier::Frontier& x) { return Blacklisted(x.position); }),
            f.end());
    if (has_rgb && !goal.empty()) {
      for (const frontier::Frontier& x : f) {
        INTENTNAV_RETURN_IF_ERROR(
            memory.RememberFrontier(x.position.x(), x.position.y(), rgb, last_rgb_stamp));
      }
    }
    current_frontiers = std::move(f);
    map_dirty = false;
    latency.Add(LatencyModule::kFrontiers, MsSince(t0));
    return Status::Ok();
  }

  // The planner's map of `rect` (clipped to the global window).
  Status LoadPlanner(const map::CellRect& rect, std::vector<uint8_t>* flags) {
    flags->resize(rect.area());
    map.ReadFlags(rect, flags->data(), static_cast<std::size_t>(rect.cols));
    INTENTNAV_RETURN_IF_ERROR(planner.SetMap(flags->data(), rect, options.map.resolution));
    return Status::Ok();
  }

  // A window around the agent and `points`, with a margin, inside the global window.
  map::CellRect FieldWindow(const std::vector<Eigen::Vector2d>& points) const {
    const int32_t margin =
        static_cast<int32_t>(std::ceil(options.selection.field_margin / options.map.resolution));
    map::CellRect r = Around(map.agent_cell(), margin);
    for (const Eigen::Vector2d& p : points)
      r = Union(r, Around(geometry().WorldToCell(p.x(), p.y()), margin));
    return Intersect(r, map.GlobalWindow());
  }

  Status Render(const std::vector<candidates::Candidate>& cands, bool draw_ids,
                cv::Mat* out) const {
    const map::CellRect crop = map.LocalWindow();
    std::vector<uint8_t> flags(crop.area());
    map.ReadFlags(crop, flags.data(), static_cast<std::size_t>(crop.cols));
    render::BevScene scene;
    scene.flags = flags.data();
    scene.size = crop.cols;
    const map::CellIndex a = map.agent_cell();
    scene.agent = {a.row - crop.row0 + 0.5, a.col - crop.col0 + 0.5};
    scene.agent_yaw = AgentYaw();
    scene.camera_hfov = options.camera_hfov;
    scene.camera_yaw_offset = options.camera_mount.yaw;
    scene.trajectory.reserve(trajectory.size());
    const double r = options.map.resolution;
    for (const Eigen::Vector2d& p : trajectory) {
      scene.trajectory.push_back({-p.y() / r - crop.row0, p.x() / r - crop.col0});
    }
    for (const candidates::Candidate& c : cands) {
      if (c.type == policy::CandidateType::kTarget) {
        scene.target = c.pixel;
      } else {
        scene.frontiers.push_back(c.pixel);
      }
    }
    scene.draw_ids = draw_ids;
    render::BevRenderer renderer;
    return renderer.Render(scene, out);
  }

  // Nothing reachable is left: forgets the given-up frontiers and the bump marks, which are
  // guesses (the map has changed since), so that the next candidate set may hold them again.
  // False when there is nothing to forget or the goal's recoveries are spent.
  bool Recover() {
    if (recoveries >= options.selection.recoveries || (blacklist.empty() && bump_cells.empty()))
      return false;
    ++recoveries;
    Log(LogLevel::kInfo, "navigator: nothing reachable; forgetting " +
                             std::to_string(blacklist.size()) + " given-up frontiers and " +
                             std::to_string(bump_cells.size()) + " bump-marked cells (recovery " +
                             std::to_string(recoveries) + " of " +
                             std::to_string(options.selection.recoveries) + ")");
    blacklist.clear();
    for (const map::CellIndex& c : bump_cells) map.grid().Unset(c, map::kOccupied);
    bump_cells.clear();
    map_dirty = true;
    return true;
  }

  // A decision that queued nothing exhausts the search when nothing is followed or the
  // follower asked for it; otherwise the current waypoint stays.
  bool Exhausts(bool queued, Trigger trigger) const {
    return !queued && (!scheduler.waypoint() || trigger == Trigger::kRequested);
  }

  // Builds the candidate set, render and prompt of a decision and queues it for the worker;
  // recovers first when it would exhaust the search.
  Status RequestDecision(double now, Trigger trigger, bool* queued) {
    INTENTNAV_RETURN_IF_ERROR(BuildDecision(now, trigger, queued));
    if (!Exhausts(*queued, trigger) || !Recover()) return Status::Ok();
    INTENTNAV_RETURN_IF_ERROR(RefreshFrontiers());
    return BuildDecision(now, trigger, queued);
  }

  // The candidate set of `frontiers` (and the target's navigable point) with geodesic
  // distances from the agent on the planner's traversable mask: unreachable frontiers are
  // dropped and "nearest" is geodesic. has_field: the agent's cell is on that mask.
  Status ReachableCandidates(const std::vector<frontier::Frontier>& frontier_set,
                             const std::optional<Eigen::Vector2d>& target_point,
                             std::vector<candidates::Candidate>* cands, bool* has_field) {
    std::vector<Eigen::Vector2d> points;
    for (const frontier::Frontier& f : frontier_set) points.push_back(f.position);
    if (target_point) points.push_back(*target_point);
    std::vector<uint8_t> flags;
    INTENTNAV_RETURN_IF_ERROR(LoadPlanner(FieldWindow(points), &flags));
    eval::GeodesicField field(eval::NoCornerCutting());
    *has_field = planner.DistanceField(map.agent_cell(), &field).ok();
    candidates::CandidateSetInput in;
    in.frontiers = &frontier_set;
    in.target = target_point;
    in.crop = map.LocalWindow();
    in.resolution = options.map.resolution;
    in.agent = Agent();
    in.agent_yaw = AgentYaw();
    in.agent_field = *has_field ? &field : nullptr;
    in.reach_radius = options.planner.snap_radius;  // what PlanPath will snap to
    INTENTNAV_RETURN_IF_ERROR(candidates::BuildCandidateSet(in, cands));
    candidates::SetTrajectoryDistances(trajectory, cands);
    return Status::Ok();
  }

  Status BuildDecision(double now, Trigger trigger, bool* queued) {
    *queued = false;
    const auto t0 = Clock::now();
    // A held-back target is still offered when there is nothing else to choose.
    const std::optional<target::TargetHypothesis> tgt =
        now >= target_hold_until || current_frontiers.empty() ? verifier.target() : std::nullopt;
    std::vector<candidates::Candidate> cands;
    bool has_field = false;
    INTENTNAV_RETURN_IF_ERROR(ReachableCandidates(
        current_frontiers, tgt ? std::optional(tgt->waypoint) : std::nullopt, &cands, &has_field));
    if (cands.empty()) {
      if (LogEnabled(LogLevel::kInfo)) {
        Log(LogLevel::kInfo,
            "navigator: no reachable candidate: " + std::to_string(current_frontiers.size()) +
                " frontiers (" + std::to_string(blacklist.size()) + " blacklisted points), " +
                (has_field ? "distance field ok" : "agent cell not traversable"));
      }
      latency.Add(LatencyModule::kCycle, MsSince(t0));
      return Status::Ok();
    }
    const std::shared_ptr<policy::Selector> selector = plugin ? plugin : baseline;
    if (!channel) INTENTNAV_RETURN_IF_ERROR(StartWorker());
    auto input = std::make_shared<policy::SelectorInput>();
    policy::SelectorInput& si = *input;
    si.goal = goal;
    si.agent = Agent();
    si.agent_yaw = AgentYaw();
    policy::PromptInput pin;
    pin.goal = goal;
    const map::CellIndex a = map.agent_cell();
    const map::CellRect crop = map.LocalWindow();
    pin.agent_row = a.row - crop.row0;
    pin.agent_col = a.col - crop.col0;
    pin.agent_yaw_deg = si.agent_yaw * 180.0 / M_PI;
    // The frontier nearest the followed waypoint carries the intent over (policy::kFollowedRadius).
    const std::optional<Waypoint>& followed_wp = scheduler.waypoint();
    const int32_t followed_index = followed_wp && !followed_wp->is_target
                                       ? candidates::NearestFrontierWithin(
                                             cands, followed_wp->position, policy::kFollowedRadius)
                                       : -1;
    for (const candidates::Candidate& c : cands) {
      policy::SelectorCandidate sc;
      sc.type = c.type;
      sc.world = c.world;
      sc.feature = c.feature;
      sc.geodesic = c.geodesic;
      sc.trajectory_distance = c.trajectory_distance;
      sc.followed = static_cast<int32_t>(si.candidates.size()) == followed_index;
      si.candidates.push_back(sc);
      policy::PromptCandidate pc;
      pc.type = c.type;
      pc.row = static_cast<int>(std::floor(c.pixel.row));
      pc.col = static_cast<int>(std::floor(c.pixel.col));
      pc.image = c.id;
      pin.candidates.push_back(pc);
    }
    const auto tr = Clock::now();
    INTENTNAV_RETURN_IF_ERROR(Render(cands, false, &si.bev));
    latency.Add(LatencyModule::kRender, MsSince(tr));
    policy::Prompt prompt;
    INTENTNAV_RETURN_IF_ERROR(policy::BuildPrompt(pin, &prompt));
    si.prompt = prompt.text;
    si.images.resize(cands.size());
    si.image_ids.resize(cands.size());
    for (std::size_t i = 0; i < cands.size(); ++i) {
      const candidates::Candidate& c = cands[i];
      si.image_ids[i] = c.type == policy::CandidateType::kTarget
                            ? memory.TargetImageId()
                            : memory.FrontierImageId(c.world.x(), c.world.y());
      // A candidate without a memory image (or one the selector has cached) gets an empty Mat.
      if (si.image_ids[i] != 0 && selector->NeedsImage(si.image_ids[i])) {
        (void)CandidateImageOf(c, &si.images[i]);
      }
    }
    SelectionRequest req;
    req.id = next_decision++;
    req.epoch = epoch;
    req.selector = selector;
    req.input = input;
    DecisionRecord rec;
    rec.id = req.id;
    rec.stamp = now;
    rec.trigger = trigger;
    rec.followed = followed_index;
    rec.candidates = std::move(cands);
    rec.bev = si.bev;
    rec.prompt = std::move(prompt);
    last = std::move(rec);
    has_last = true;
    last_input = std::move(input);
    in_flight = true;
    flight_id = req.id;
    flight_epoch = epoch;
    flight_stamp = now;
    flight_selector = selector->name();
    ++stats.requests;
    fresh_target = false;
    force_decision = false;
    *queued = true;
    {
      std::lock_guard<std::mutex> lock(channel->mutex);
      channel->pending = std::move(req);
    }
    channel->work_cv.notify_one();
    latency.Add(LatencyModule::kCycle, MsSince(t0));
    return Status::Ok();
  }

  Status CandidateImageOf(const candidates::Candidate& c, cv::Mat* out) {
    if (c.type == policy::CandidateType::kTarget) return memory.TargetImage(out);
    return memory.FrontierImage(c.world.x(), c.world.y(), out);
  }

  Status StartWorker() {
    auto ch = std::make_shared<WorkerChannel>();
    try {
      worker = std::thread([ch, c = counters] { WorkerLoop(ch, c); });
    } catch (const std::system_error& e) {
      return Status(StatusCode::kInternal,
                    std::string("cannot start the selector thread: ") + e.what());
    }
    channel = std::move(ch);
    return Status::Ok();
  }

  // Gives the worker up (mutex held): a running Select is left to finish on its detached
  // thread, which then discards the answer and exits; a fresh worker starts on demand.
  void AbandonWorker() {
    if (!channel) return;
    {
      std::lock_guard<std::mutex> lock(channel->mutex);
      channel->stop = true;
      channel->pending.reset();
      channel->done.reset();
      if (channel->busy) {
        channel->abandoned = true;
        counters->hung_workers.fetch_add(1);
      }
    }
    channel->work_cv.notify_all();
    channel->done_cv.notify_all();
    if (worker.joinable()) worker.detach();
    channel.reset();
  }

  // Drops a queued selection and any unapplied answer (SetGoal, Reset); a running one is
  // left to finish and discarded as stale.
  void DropSelection() {
    if (!channel) {
      in_flight = false;
      return;
    }
    std::lock_guard<std::mutex> lock(channel->mutex);
    channel->pending.reset();
    channel->done.reset();
    if (!channel->busy) in_flight = false;
  }

  bool CurrentFlight() const { return flight_epoch == epoch && has_last && last.id == flight_id; }

  // Resolves `last` with `probabilities` from `who` (validated by the caller).
  Status Commit(double now, int chosen, std::vector<double> probabilities, const std::string& who,
                bool by_fallback, const std::string& failure, bool* applied,
                std::vector<WaypointEvent>* events) {
    const candidates::Candidate& c = last.candidates[static_cast<std::size_t>(chosen)];
    Waypoint w;
    w.position = c.world;
    w.is_target = c.type == policy::CandidateType::kTarget;
    INTENTNAV_RETURN_IF_ERROR(scheduler.OnDecision(now, w));
    last.probabilities = std::move(probabilities);
    last.chosen = chosen;
    last.selector = who;
    last.fallback = by_fallback;
    last.failure = failure;
    followed = last.id;
    followed_fallback = by_fallback;
    exhausted = false;
    *applied = true;
    events->push_back({WaypointEventKind::kNewWaypoint, now, w, last.id});
    return Status::Ok();
  }

  // The selector of `last` failed (`failure`, a kSelectorFailed or kTimeout status): the
  // fallback baseline decides on the same candidates, or, without one, the failure is
  // returned and nothing changes but the record's `failure`.
  Status Fallback(double now, const Status& failure, bool* applied,
                  std::vector<WaypointEvent>* events) {
    last.failure = failure.message();
    if (!fallback || !last_input) {
      Log(LogLevel::kWarn, "navigator: decision " + std::to_string(last.id) + ": " +
                               failure.message() + "; no fallback (selection.fallback none)");
      return failure;
    }
    std::vector<double> p;
    Status s;
    try {
      s = fallback->Select(*last_input, &p);
    } catch (const std::exception& e) {
      s = Status(StatusCode::kInternal, std::string("fallback threw: ") + e.what());
    }
    int chosen = -1;
    if (s.ok() && p.size() != last.candidates.size())
      s = Status(StatusCode::kInternal, "fallback answered the wrong size");
    if (s.ok()) s = policy::Decide(p, &rng, &chosen);
    if (!s.ok()) {
      Log(LogLevel::kError, "navigator: decision " + std::to_string(last.id) + ": " +
                                failure.message() + "; the fallback failed too: " + s.message());
      return Status(failure.code(), failure.message() + "; fallback '" + fallback->name() +
                                        "' failed: " + s.message());
    }
    ++stats.fallbacks;
    Log(LogLevel::kWarn, "navigator: decision " + std::to_string(last.id) + ": " +
                             failure.message() + "; decided by fallback '" + fallback->name() +
                             "'");
    return Commit(now, chosen, std::move(p), fallback->name(), true, failure.message(), applied,
                  events);
  }

  // Applies a finished selection; returns the selector's failure when no fallback decided.
  Status ApplyDone(double now, SelectionResult res, bool* applied,
                   std::vector<WaypointEvent>* events) {
    latency.Add(LatencyModule::kSelection, res.ms);
    if (res.epoch != epoch || !has_last || res.id != last.id) {
      ++stats.stale;
      return Status::Ok();
    }
    Status failure = CheckAnswer(res, last.candidates.size(), flight_selector);
    int chosen = -1;
    if (failure.ok()) {
      const Status d = policy::Decide(res.probabilities, &rng, &chosen);
      if (!d.ok()) {
        failure = Status(
            StatusCode::kSelectorFailed,
            "selector '" + flight_selector + "' returned an invalid distribution: " + d.message());
      }
    }
    if (!failure.ok()) {
      if (!res.status.ok()) {
        ++stats.errors;
      } else {
        ++stats.invalid;
      }
      return Fallback(now, failure, applied, events);
    }
    ++stats.answered;
    return Commit(now, chosen, std::move(res.probabilities), flight_selector, false, "", applied,
                  events);
  }

  // Collects a finished selection or, past selection.timeout of navigator time, abandons
  // the running one; then resolves the decision. Mutex held.
  Status Resolve(double now, bool* applied, std::vector<WaypointEvent>* events) {
    *applied = false;
    if (!in_flight || !channel) return Status::Ok();
    std::optional<SelectionResult> res;
    bool timed_out = false;
    {
      std::lock_guard<std::mutex> lock(channel->mutex);
      if (channel->done) {
        res = std::move(channel->done);
        channel->done.reset();
      } else if (options.selection.timeout > 0.0 &&
                 now - flight_stamp > options.selection.timeout) {
        timed_out = true;
      }
    }
    if (res) {
      in_flight = false;
      return ApplyDone(now, std::move(*res), applied, events);
    }
    if (!timed_out) return Status::Ok();
    AbandonWorker();
    in_flight = false;
    if (!CurrentFlight()) {
      ++stats.stale;
      return Status::Ok();
    }
    ++stats.timeouts;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f", options.selection.timeout);
    return Fallback(
        now,
        Status(StatusCode::kTimeout, "selector '" + flight_selector + "' did not answer within " +
                                         buf + " s (abandoned)"),
        applied, events);
  }

  // Copies a depth frame as float metres for target localisation.
  // Whether (x, y) can hold the target's navigable point: on the planner's mask, reachable
  // from the agent, and the robot fits there (FCL footprint) facing the way it would arrive.
  // The mask (around the agent and the first point asked, with selection.field_margin, which
  // covers every category's shift) is loaded on the first question; a loading failure stays
  // in `status`.
  struct TargetReach {
    std::vector<uint8_t> flags;
    std::optional<eval::GeodesicField> field;
    Status status;
  };
  bool TargetReachable(double x, double y, TargetReach* r) {
    if (!r->field) {
      const map::CellRect rect = FieldWindow({Eigen::Vector2d(x, y)});
      r->field.emplace(eval::NoCornerCutting());
      r->status = LoadPlanner(rect, &r->flags);
      if (r->status.ok()) r->status = planner.DistanceField(map.agent_cell(), &*r->field);
      if (r->status.ok())
        r->status = footprint.SetMap(r->flags.data(), rect, options.map.resolution, false);
    }
    if (!r->status.ok() || !std::isfinite(r->field->DistanceAt(x, y))) return false;
    const Eigen::Vector2d from = Agent();
    const double yaw = std::atan2(y - from.y(), x - from.x());
    bool collides = true;
    return footprint.Collides({x, y}, yaw, &collides).ok() && !collides;
  }

  // At the target's waypoint but farther than target.approach_distance from the object: the
  // waypoint was placed on the map as seen from afar. Before stopping, move it to a navigable
  // point nearer the object on the current map, if there is one (then the robot goes on).
  void ApproachTarget(double now, const Eigen::Vector2d& agent,
                      std::vector<WaypointEvent>* events) {
    const std::optional<target::TargetHypothesis>& t = verifier.target();
    const std::optional<Waypoint>& w = scheduler.waypoint();
    if (!t || !w || !w->is_target || options.target.approach_distance <= 0.0) return;
    if ((agent - t->object.head<2>()).norm() <= options.target.approach_distance) return;
    TargetReach reach;
    const bool moved =
        verifier.Approach(agent, [&](double x, double y) { return TargetReachable(x, y, &reach); });
    if (!moved) return;
    scheduler.MoveWaypoint(verifier.target()->waypoint);
    events->push_back({WaypointEventKind::kNewWaypoint, now, *scheduler.waypoint(), followed});
    if (LogEnabled(LogLevel::kInfo)) {
      const double d = (verifier.target()->waypoint - t->object.head<2>()).norm();
      Log(LogLevel::kInfo, "navigator: target waypoint moved nearer the object (" +
                               std::to_string(d) + " m from it)");
    }
  }

  // Keeps the frame for localising detections. Only depth in the valid range
  // (depth.min_range .. max_range, as for mapping) is kept: simulators and many sensors clamp
  // what is beyond their range to the limit, and a far object's mask at the clamp distance
  // would put the target short of where it is.
  void KeepDepth(const DepthFrame& f, const Pose3& camera) {
    const int32_t w = f.image.width, h = f.image.height;
    const float lo = static_cast<float>(options.depth.filter.min_range);
    const float hi = static_cast<float>(options.depth.filter.max_range);
    const auto valid = [&](float z) { return std::isfinite(z) && z >= lo && z <= hi ? z : 0.f; };
    depth_m.resize(static_cast<std::size_t>(w) * h);
    const std::size_t elem = f.image.encoding == map::DepthEncoding::kFloat32Metres ? 4 : 2;
    const std::size_t stride =
        f.image.stride_bytes ? f.image.stride_bytes : static_cast<std::size_t>(w) * elem;
    const auto* base = static_cast<const uint8_t*>(f.image.data);
    for (int32_t v = 0; v < h; ++v) {
      float* out = depth_m.data() + static_cast<std::size_t>(v) * w;
      if (f.image.encoding == map::DepthEncoding::kFloat32Metres) {
        const auto* row = reinterpret_cast<const float*>(base + v * stride);
        for (int32_t u = 0; u < w; ++u) out[u] = valid(row[u]);
      } else {
        const auto* row = reinterpret_cast<const uint16_t*>(base + v * stride);
        for (int32_t u = 0; u < w; ++u) out[u] = valid(row[u] * 0.001f);
      }
    }
    depth_w = w;
    depth_h = h;
    depth_k = f.intrinsics;
    depth_camera = camera;
  }
};

Navigator::Navigator(const NavigatorOptions& options)
    : impl_(std::make_unique<Impl>(options)), options_(options) {}

Navigator::~Navigator() {
  // No lock on mutex_ while waiting: a running selector may call back into the navigator
  // (the C plug-in reads LastDecision). A selector still running after selection.timeout s
  // of wall time (0: however long it takes) is abandoned on its detached thread.
  Impl& s = *impl_;
  const std::shared_ptr<WorkerChannel> ch = s.channel;
  if (!ch) return;
  bool busy = false;
  {
    std::unique_lock<std::mutex> lock(ch->mutex);
    ch->stop = true;
    ch->pending.reset();
    ch->work_cv.notify_all();
    const auto idle = [&] { return !ch->busy; };
    if (s.options.selection.timeout > 0.0) {
      ch->done_cv.wait_for(lock, std::chrono::duration<double>(s.options.selection.timeout), idle);
    } else {
      ch->done_cv.wait(lock, idle);
    }
    busy = ch->busy;
    if (busy) {
      ch->abandoned = true;
      s.counters->hung_workers.fetch_add(1);
    }
  }
  if (busy) {
    Log(LogLevel::kWarn, "navigator: destroyed while selector '" + s.flight_selector +
                             "' is still running; its thread is detached");
    s.worker.detach();
  } else if (s.worker.joinable()) {
    s.worker.join();
  }
}

Status Navigator::Create(const NavigatorOptions& options, std::unique_ptr<Navigator>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "output navigator is NULL");
  INTENTNAV_RETURN_IF_ERROR(config::ValidateNavigatorOptions(options));
  INTENTNAV_RETURN_IF_ERROR(planning::FootprintChecker::Validate(options.footprint));
  std::unique_ptr<policy::Selector> baseline;
  INTENTNAV_RETURN_IF_ERROR(policy::MakeSelector(options.selection.selector, options.selection.seed,
                                                 options.selection.model, &baseline));
  std::unique_ptr<policy::Selector> fallback;
  if (options.selection.fallback != "none") {
    INTENTNAV_RETURN_IF_ERROR(
        policy::MakeSelector(options.selection.fallback, options.selection.seed, &fallback));
  }
  std::unique_ptr<Navigator> nav(new Navigator(options));
  nav->impl_->baseline = std::move(baseline);
  nav->impl_->fallback = std::move(fallback);
  INTENTNAV_RETURN_IF_ERROR(nav->impl_->StartWorker());
  *out = std::move(nav);
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------
// Ingest

Status Navigator::PushPose(double stamp, const Pose3& body_pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  if (IsFinite(body_pose)) INTENTNAV_RETURN_IF_ERROR(CheckPosition(body_pose, "pose position"));
  INTENTNAV_RETURN_IF_ERROR(s.poses.Push(stamp, body_pose));
  const double yaw = YawOf(body_pose);
  if (s.sweeping) {
    // The first pose of an episode (after Reset) has nothing to turn from.
    if (s.map.has_agent()) s.swept += std::abs(WrapAngle(yaw - s.sweep_last_yaw));
    s.sweep_last_yaw = yaw;
  }
  s.map.UpdateAgent(body_pose);
  s.RecordTrajectory(body_pose.translation().head<2>());
  s.map_dirty = true;
  return Status::Ok();
}

Status Navigator::PushDepth(const DepthFrame& frame, map::DepthIntegrationStats* stats) {
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  INTENTNAV_RETURN_IF_ERROR(map::ValidateDepthImage(frame.image, frame.intrinsics));
  INTENTNAV_RETURN_IF_ERROR(CheckFrameStamp(frame.stamp, s.has_depth, s.last_depth_stamp, "depth",
                                            s.options.pose_history.max_time_jump, &s.depth_jump));
  Pose3 body;
  INTENTNAV_RETURN_IF_ERROR(s.poses.Lookup(frame.stamp, &body));
  Pose3 camera = body * s.camera_mount;
  if (frame.has_camera_pose) {
    if (!IsFinite(frame.camera_pose)) {
      return Status(StatusCode::kNonFinite, "depth camera pose contains NaN or inf");
    }
    camera = frame.camera_pose;
    if ((camera.translation() - body.translation()).norm() > kMaxCameraOffset) {
      return Status(StatusCode::kInvalidArgument,
                    "depth camera pose is more than 50 m from the body pose at the frame stamp");
    }
  }
  const auto t0 = Clock::now();
  INTENTNAV_RETURN_IF_ERROR(
      s.depth.Integrate(frame.image, frame.intrinsics, camera, body, &s.map, stats));
  s.latency.Add(LatencyModule::kMapUpdate, MsSince(t0));
  s.KeepDepth(frame, camera);
  s.has_depth = true;
  s.last_depth_stamp = frame.stamp;
  s.map_dirty = true;
  return Status::Ok();
}

Status Navigator::PushLidar(const LidarFrame& frame, map::LidarIntegrationStats* stats) {
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  INTENTNAV_RETURN_IF_ERROR(CheckFrameStamp(frame.stamp, s.has_lidar, s.last_lidar_stamp, "LiDAR",
                                            s.options.pose_history.max_time_jump, &s.lidar_jump));
  Pose3 body;
  INTENTNAV_RETURN_IF_ERROR(s.poses.Lookup(frame.stamp, &body));
  const auto t0 = Clock::now();
  INTENTNAV_RETURN_IF_ERROR(
      s.lidar.Integrate(frame.scan, body * s.lidar_mount, body, &s.map, stats));
  s.latency.Add(LatencyModule::kMapUpdate, MsSince(t0));
  s.has_lidar = true;
  s.last_lidar_stamp = frame.stamp;
  s.map_dirty = true;
  return Status::Ok();
}

Status Navigator::PushRgb(const RgbFrame& f) {
  if (f.data == nullptr) return Status(StatusCode::kNullArgument, "RGB data is NULL");
  if (f.width <= 0 || f.height <= 0 || f.width > kMaxImageSide || f.height > kMaxImageSide) {
    return Status(StatusCode::kSizeMismatch, "RGB size " + std::to_string(f.width) + "x" +
                                                 std::to_string(f.height) + " is outside 1..16384");
  }
  if (f.encoding != PixelEncoding::kRgb8 && f.encoding != PixelEncoding::kBgr8) {
    return Status(StatusCode::kUnsupportedEncoding, "RGB encoding must be RGB8 or BGR8");
  }
  const std::size_t packed = static_cast<std::size_t>(f.width) * 3;
  const std::size_t stride = f.stride_bytes ? f.stride_bytes : packed;
  INTENTNAV_RETURN_IF_ERROR(map::ValidateRowStride(stride, packed, "RGB"));
  const bool has_intrinsics = f.intrinsics.fx != 0.0 || f.intrinsics.fy != 0.0 ||
                              f.intrinsics.cx != 0.0 || f.intrinsics.cy != 0.0;
  if (!f.panorama && has_intrinsics) {
    INTENTNAV_RETURN_IF_ERROR(
        map::ValidatePlausibleIntrinsics(f.intrinsics, f.width, f.height, "RGB"));
  }
  if (f.panorama && f.width != 2 * f.height) {
    return Status(StatusCode::kSizeMismatch, "an equirectangular panorama must be 2:1");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  INTENTNAV_RETURN_IF_ERROR(CheckFrameStamp(f.stamp, s.has_rgb, s.last_rgb_stamp, "RGB",
                                            s.options.pose_history.max_time_jump, &s.rgb_jump));
  // Wrap, then convert / reproject into a new buffer: the caller's memory is not kept.
  const cv::Mat wrapped(f.height, f.width, CV_8UC3, const_cast<uint8_t*>(f.data), stride);
  cv::Mat view;
  if (f.panorama) {
    if (s.panorama_w != f.width || s.panorama_h != f.height) {
      PanoramaReprojector p;
      INTENTNAV_RETURN_IF_ERROR(p.Configure(f.width, f.height, s.options.panorama));
      s.panorama = std::move(p);
      s.panorama_w = f.width;
      s.panorama_h = f.height;
    }
    INTENTNAV_RETURN_IF_ERROR(s.panorama.Reproject(wrapped, &view));
  } else {
    view = wrapped;
  }
  cv::Mat rgb;
  if (f.encoding == PixelEncoding::kBgr8) {
    cv::cvtColor(view, rgb, cv::COLOR_BGR2RGB);
  } else {
    rgb = view.clone();
  }
  s.rgb = std::move(rgb);
  if (f.panorama) {
    s.rgb_k = s.panorama.intrinsics();
  } else if (f.intrinsics.fx > 0.0 && f.intrinsics.fy > 0.0) {
    s.rgb_k = f.intrinsics;
  } else {
    s.rgb_k = map::IntrinsicsFromHfov(f.width, f.height, s.options.camera_hfov);
  }
  s.has_rgb = true;
  s.last_rgb_stamp = f.stamp;
  return Status::Ok();
}

Status Navigator::PushDetections(double stamp, const std::vector<target::Detection>& dets) {
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  INTENTNAV_RETURN_IF_ERROR(CheckFrameStamp(stamp, s.has_detections, s.last_detection_stamp,
                                            "detection", s.options.pose_history.max_time_jump,
                                            &s.detection_jump));
  if (s.goal.empty()) return Status(StatusCode::kNotReady, "no goal set");
  for (const target::Detection& d : dets) {
    if (!std::isfinite(d.confidence) || d.confidence < 0.0 || d.confidence > 1.0) {
      return Status(StatusCode::kInvalidArgument, "detection confidence must be in [0, 1]");
    }
    if (d.x1 <= d.x0 || d.y1 <= d.y0 || d.x0 < 0 || d.y0 < 0) {
      return Status(StatusCode::kInvalidArgument, "detection box is empty or negative");
    }
    if (!d.mask.empty() && d.mask.size() != static_cast<std::size_t>(d.x1 - d.x0) * (d.y1 - d.y0)) {
      return Status(StatusCode::kSizeMismatch, "detection mask does not match its box");
    }
  }
  const bool depth_in_sync =
      s.has_depth && std::abs(stamp - s.last_depth_stamp) <= s.options.selection.detection_sync;
  // What localises the detections is checked before the pose, so a frame without depth
  // nearby is NOT_READY (as documented) even when its stamp also has no pose.
  if (!depth_in_sync && !s.has_lidar) {
    return Status(StatusCode::kNotReady,
                  "no depth frame within " + std::to_string(s.options.selection.detection_sync) +
                      " s of the detections and no LiDAR map to ray cast in");
  }
  if (!depth_in_sync && !s.has_rgb) {
    return Status(StatusCode::kNotReady, "no RGB frame for the detections");
  }
  Pose3 body;
  INTENTNAV_RETURN_IF_ERROR(s.poses.Lookup(stamp, &body));
  target::TargetEvent event = target::TargetEvent::kNone;
  // Reachability for the navigable shift, loaded only when a frame accepts a target.
  Impl::TargetReach reach;
  const target::ReachableFn reachable = [&](double x, double y) {
    return s.TargetReachable(x, y, &reach);
  };
  if (depth_in_sync) {
    if (s.depth_w > 0 && std::any_of(dets.begin(), dets.end(), [&](const target::Detection& d) {
          return d.x1 > s.depth_w || d.y1 > s.depth_h;
        })) {
      return Status(StatusCode::kSizeMismatch, "detection box exceeds the depth image");
    }
    target::TargetFrame tf;
    tf.stamp = stamp;
    tf.depth = s.depth_m.data();
    tf.width = s.depth_w;
    tf.height = s.depth_h;
    tf.intrinsics = s.depth_k;
    tf.camera_pose = s.depth_camera;
    tf.agent_pose = body;
    INTENTNAV_RETURN_IF_ERROR(s.verifier.Update(tf, dets, reachable, &event));
  } else {
    // LiDAR-only robots (appendix D): the best matching box's bearing, ray cast in the map.
    target::RayCastFrame rf;
    rf.stamp = stamp;
    rf.width = s.rgb.cols;
    rf.intrinsics = s.rgb_k;
    rf.camera_pose = body * s.camera_mount;
    rf.agent_pose = body;
    const target::RayCastFn locate = [&](double u, Eigen::Vector2d* hit) {
      bool found = false;
      const Status st =
          target::LocateByRayCast(s.map, rf.intrinsics, rf.camera_pose, u, {}, hit, &found);
      return st.ok() && found;
    };
    INTENTNAV_RETURN_IF_ERROR(s.verifier.UpdateByRayCast(rf, dets, locate, reachable, &event));
  }
  if (!reach.status.ok()) Log(LogLevel::kWarn, "target reachability: " + reach.status.message());
  if (event == target::TargetEvent::kAccepted) {
    s.fresh_target = true;
    if (s.has_rgb) INTENTNAV_RETURN_IF_ERROR(s.memory.RememberTarget(s.rgb, stamp));
  } else if (event == target::TargetEvent::kRemoved) {
    s.memory.ClearTarget();
    const std::optional<Waypoint>& w = s.scheduler.waypoint();
    if (w && w->is_target) s.force_decision = true;
  }
  s.has_detections = true;
  s.last_detection_stamp = stamp;
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------
// Episode

Status Navigator::SetGoal(const std::string& category) {
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  const std::vector<std::string>& known = s.options.target.categories;
  if (std::find(known.begin(), known.end(), category) == known.end()) {
    return Status(StatusCode::kUnknownCategory,
                  "goal " + config::Echo(category) + " is not a configured ObjectNav category");
  }
  INTENTNAV_RETURN_IF_ERROR(s.verifier.SetGoal(category));
  s.goal = category;
  s.memory.Clear();
  s.scheduler.Reset();
  s.fresh_target = false;
  s.force_decision = false;
  s.exhausted = false;
  s.stop_announced = false;
  s.blacklist.clear();
  s.recoveries = 0;
  s.hold_target_requested = false;
  s.target_hold_until = -1.0;
  s.has_last = false;
  s.followed = 0;
  s.followed_fallback = false;
  s.DropSelection();
  s.has_update = false;
  ++s.epoch;
  s.sweeping = s.options.selection.sweep_angle > 0.0;
  s.swept = 0.0;
  s.has_sweep_start = false;
  if (s.map.has_agent()) s.sweep_last_yaw = s.AgentYaw();
  s.map_dirty = true;
  return Status::Ok();
}

Status Navigator::Reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  s.poses = PoseHistory(s.options.pose_history);
  s.map = map::BevMap(s.options.map);
  s.verifier = target::TargetVerifier(s.options.target);
  s.memory.Clear();
  s.scheduler.Reset();
  s.goal.clear();
  s.has_depth = s.has_lidar = s.has_rgb = s.has_detections = false;
  s.rgb.release();
  s.depth_w = s.depth_h = 0;
  s.current_frontiers.clear();
  s.trajectory.clear();
  s.blacklist.clear();
  s.bump_cells.clear();
  s.recoveries = 0;
  s.hold_target_requested = false;
  s.target_hold_until = -1.0;
  s.sweeping = false;
  s.has_sweep_start = false;
  s.fresh_target = s.force_decision = s.exhausted = s.stop_announced = false;
  s.has_last = false;
  s.followed = 0;
  s.followed_fallback = false;
  s.DropSelection();
  s.has_update = false;
  s.rng.seed(s.options.selection.seed);
  ++s.epoch;
  s.map_dirty = true;
  return Status::Ok();
}

Status Navigator::SetSelector(std::unique_ptr<policy::Selector> selector) {
  std::lock_guard<std::mutex> lock(mutex_);
  impl_->plugin = std::shared_ptr<policy::Selector>(std::move(selector));
  return Status::Ok();
}

void Navigator::SetWaypointCallback(WaypointCallback callback) {
  std::lock_guard<std::mutex> lock(mutex_);
  impl_->callback = std::move(callback);
}

Status Navigator::Update(double now, UpdateResult* result) {
  if (result == nullptr) return Status(StatusCode::kNullArgument, "update result is NULL");
  if (!std::isfinite(now)) return Status(StatusCode::kNonFinite, "update time is not finite");
  std::vector<WaypointEvent> events;
  WaypointCallback callback;
  Status status;
  UpdateResult r;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Impl& s = *impl_;
    if (s.goal.empty()) {
      *result = r;
      return Status::Ok();
    }
    if (!s.map.has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
    if (s.has_update && now < s.last_update) {
      return Status(StatusCode::kTimeBackwards, "update time " + std::to_string(now) +
                                                    " s is before the previous update (" +
                                                    std::to_string(s.last_update) + " s)");
    }
    if (s.has_update) {
      INTENTNAV_RETURN_IF_ERROR(s.update_jump.Check(
          now, s.last_update, s.options.pose_history.max_time_jump, "update time"));
    }
    s.update_jump.Accepted();
    if (s.sweeping && !s.has_sweep_start) {
      s.has_sweep_start = true;
      s.sweep_start = now;
    }
    s.has_update = true;
    s.last_update = now;
    if (s.hold_target_requested) {
      s.hold_target_requested = false;
      s.target_hold_until = now + kTargetHoldSeconds;
      Log(LogLevel::kInfo, "navigator: the target is unreachable now; exploring for " +
                               std::to_string(kTargetHoldSeconds) + " s before offering it again");
    }
    const Eigen::Vector2d agent = s.Agent();
    bool applied = false;
    status = s.Resolve(now, &applied, &events);
    r.new_decision = applied;
    if (status.ok()) status = s.RefreshFrontiers();
    if (s.sweeping &&
        s.swept >= s.options.selection.sweep_angle - s.options.selection.sweep_tolerance) {
      s.sweeping = false;
    } else if (s.sweeping && s.options.selection.sweep_timeout > 0.0 &&
               now - s.sweep_start >= s.options.selection.sweep_timeout) {
      // A robot that does not turn (stuck, or a base that ignores turn commands) would
      // sweep forever: decide on the map seen so far.
      s.sweeping = false;
      char buf[1100];  // room for any double the format prints
      std::snprintf(buf, sizeof buf,
                    "navigator: panoramic sweep timed out after %.1f s (selection.sweep_timeout) "
                    "with %.2f of %.2f rad turned; deciding on the map so far",
                    now - s.sweep_start, s.swept, s.options.selection.sweep_angle);
      Log(LogLevel::kWarn, buf);
    }
    // Once per arrival: after STOP is announced the search (a distance field) is not rerun
    // on every update of a robot that keeps calling.
    if (status.ok() && !s.sweeping && !s.stop_announced && s.scheduler.ShouldStop(agent))
      s.ApproachTarget(now, agent, &events);
    if (status.ok() && !s.sweeping && !s.in_flight && !s.scheduler.ShouldStop(agent)) {
      Trigger trigger = Trigger::kNone;
      status = s.scheduler.Check(now, agent, s.fresh_target, &trigger);
      if (status.ok() && s.force_decision) trigger = Trigger::kRequested;
      if (status.ok() && trigger != Trigger::kNone) {
        bool queued = false;
        status = s.RequestDecision(now, trigger, &queued);
        if (status.ok()) {
          r.trigger = trigger;
          if (s.Exhausts(queued, trigger)) {
            // A request made while following is answered; without a waypoint it stays.
            if (s.scheduler.waypoint()) s.force_decision = false;
            if (!s.exhausted) events.push_back({WaypointEventKind::kExhausted, now, {}, 0});
            s.exhausted = true;
          }
        }
      }
    }
    if (!status.ok() && status.code() != StatusCode::kSelectorFailed &&
        status.code() != StatusCode::kTimeout)
      return status;
    const std::optional<Waypoint>& w = s.scheduler.waypoint();
    r.has_waypoint = w.has_value() && !s.exhausted;
    if (w) r.waypoint = *w;
    r.decision = s.followed;
    r.fallback = s.followed != 0 && s.followed_fallback;
    r.candidates = s.has_last ? static_cast<int32_t>(s.last.candidates.size()) : 0;
    if (s.sweeping) {
      r.state = NavState::kSweeping;
    } else if (s.scheduler.ShouldStop(agent)) {
      r.state = NavState::kStop;
      if (!s.stop_announced) events.push_back({WaypointEventKind::kStop, now, *w, s.followed});
      s.stop_announced = true;
    } else if (s.exhausted) {
      r.state = NavState::kExhausted;
    } else if (w) {
      r.state = NavState::kNavigating;
    } else {
      r.state = NavState::kDeciding;
    }
    callback = s.callback;
  }
  // Outside the lock: the callback may call back into the navigator.
  if (callback) {
    for (const WaypointEvent& e : events) callback(e);
  }
  *result = r;
  return status;
}

Status Navigator::WaitForDecision(double timeout) {
  if (!std::isfinite(timeout) || timeout < 0.0)
    return Status(StatusCode::kInvalidArgument, "timeout must be finite and >= 0");
  std::shared_ptr<WorkerChannel> ch;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!impl_->in_flight) return Status::Ok();
    ch = impl_->channel;
  }
  if (!ch) return Status::Ok();
  // On the worker's channel, not mutex_: ingest and queries go on while this waits.
  std::unique_lock<std::mutex> lock(ch->mutex);
  const bool idle = ch->done_cv.wait_for(lock, std::chrono::duration<double>(timeout), [&] {
    return ch->stop || (!ch->pending.has_value() && !ch->busy);
  });
  if (!idle) return Status(StatusCode::kTimeout, "the selector is still running");
  return Status::Ok();
}

Status Navigator::RequestDecision(bool blacklist_current) {
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  if (s.goal.empty()) return Status(StatusCode::kNotReady, "no goal set");
  const std::optional<Waypoint>& w = s.scheduler.waypoint();
  if (blacklist_current && w && !w->is_target) {
    s.blacklist.push_back(w->position);
    s.map_dirty = true;
  }
  if (blacklist_current && w && w->is_target) s.hold_target_requested = true;
  s.force_decision = true;
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------
// Queries

Status Navigator::Window(MapWindow window, map::CellRect* rect) const {
  if (rect == nullptr) return Status(StatusCode::kNullArgument, "window output is NULL");
  if (window != MapWindow::kLocal && window != MapWindow::kGlobal) {
    return Status(StatusCode::kInvalidArgument, "unknown map window");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!impl_->map.has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  *rect = window == MapWindow::kLocal ? impl_->map.LocalWindow() : impl_->map.GlobalWindow();
  return Status::Ok();
}

Status Navigator::ReadLayer(MapWindow window, map::Layer layer, uint8_t* dst,
                            std::size_t stride) const {
  if (dst == nullptr) return Status(StatusCode::kNullArgument, "layer buffer is NULL");
  if (window != MapWindow::kLocal && window != MapWindow::kGlobal) {
    return Status(StatusCode::kInvalidArgument, "unknown map window");
  }
  if (static_cast<int>(layer) < 0 || static_cast<int>(layer) > 3) {
    return Status(StatusCode::kInvalidArgument, "unknown map layer");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const map::BevMap& m = impl_->map;
  if (!m.has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  const map::CellRect rect = window == MapWindow::kLocal ? m.LocalWindow() : m.GlobalWindow();
  if (stride < static_cast<std::size_t>(rect.cols)) {
    return Status(StatusCode::kBufferTooSmall, "layer stride " + std::to_string(stride) +
                                                   " is below the window width " +
                                                   std::to_string(rect.cols));
  }
  m.ReadLayer(rect, layer, dst, stride);
  return Status::Ok();
}

Status Navigator::ExtractFrontiers(std::vector<frontier::Frontier>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "frontier output is NULL");
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  if (!s.map.has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  s.map_dirty = true;  // an explicit query always re-extracts
  INTENTNAV_RETURN_IF_ERROR(s.RefreshFrontiers());
  *out = s.current_frontiers;
  return Status::Ok();
}

Status Navigator::Diagnose(SearchDiagnostics* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "diagnostics output is NULL");
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  if (!s.map.has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  // The raw frontiers, before the blacklist, so that given-up ones are counted too.
  std::vector<frontier::Frontier> all, open;
  INTENTNAV_RETURN_IF_ERROR(s.frontiers.Extract(s.map, s.FrontierWindow(), &all));
  for (const frontier::Frontier& f : all)
    if (!s.Blacklisted(f.position)) open.push_back(f);
  std::vector<candidates::Candidate> cands;
  bool has_field = false;
  INTENTNAV_RETURN_IF_ERROR(s.ReachableCandidates(open, std::nullopt, &cands, &has_field));
  SearchDiagnostics d;
  if (!s.bump_cells.empty()) {
    // Bump marks can cut frontiers off the agent's explored component, so that they are not
    // extracted at all: count what the map would offer without them, then put them back.
    std::vector<uint8_t> was(s.bump_cells.size());
    for (std::size_t i = 0; i < s.bump_cells.size(); ++i) {
      was[i] = s.map.grid().Get(s.bump_cells[i]) & map::kOccupied;
      s.map.grid().Unset(s.bump_cells[i], map::kOccupied);
    }
    std::vector<frontier::Frontier> without;
    const Status st = s.frontiers.Extract(s.map, s.FrontierWindow(), &without);
    for (std::size_t i = 0; i < s.bump_cells.size(); ++i)
      if (was[i]) s.map.grid().Set(s.bump_cells[i], map::kOccupied);
    INTENTNAV_RETURN_IF_ERROR(st);
    d.behind_bump_marks = std::max<int32_t>(0, static_cast<int32_t>(without.size() - all.size()));
  }
  d.frontiers = static_cast<int32_t>(all.size());
  d.given_up = static_cast<int32_t>(all.size() - open.size());
  d.reachable = static_cast<int32_t>(cands.size());
  d.unreachable = static_cast<int32_t>(open.size() - cands.size());
  d.agent_on_planner_mask = has_field;
  d.bump_cells = static_cast<int32_t>(s.bump_cells.size());
  d.recoveries = s.recoveries;
  d.target = s.verifier.target().has_value();
  *out = d;
  return Status::Ok();
}

Status Navigator::LastDecision(DecisionRecord* out) const {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "decision output is NULL");
  std::lock_guard<std::mutex> lock(mutex_);
  if (!impl_->has_last) return Status(StatusCode::kNotReady, "no decision yet");
  *out = impl_->last;
  return Status::Ok();
}

Status Navigator::CandidateImage(int32_t index, cv::Mat* rgb) const {
  if (rgb == nullptr) return Status(StatusCode::kNullArgument, "image output is NULL");
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  if (!s.has_last) return Status(StatusCode::kNotReady, "no decision yet");
  if (index < 0 || index >= static_cast<int32_t>(s.last.candidates.size())) {
    return Status(StatusCode::kIndexOutOfRange, "candidate " + std::to_string(index) + " of " +
                                                    std::to_string(s.last.candidates.size()));
  }
  return s.CandidateImageOf(s.last.candidates[static_cast<std::size_t>(index)], rgb);
}

Status Navigator::RenderBev(bool draw_ids, cv::Mat* rgb) const {
  if (rgb == nullptr) return Status(StatusCode::kNullArgument, "image output is NULL");
  std::lock_guard<std::mutex> lock(mutex_);
  const Impl& s = *impl_;
  if (!s.map.has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  static const std::vector<candidates::Candidate> kNone;
  return s.Render(s.has_last ? s.last.candidates : kNone, draw_ids, rgb);
}

std::optional<target::TargetHypothesis> Navigator::target() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return impl_->verifier.target();
}

Status Navigator::PlanPath(const Eigen::Vector2d& goal, std::vector<Eigen::Vector2d>* path) const {
  if (path == nullptr) return Status(StatusCode::kNullArgument, "path output is NULL");
  if (!goal.allFinite()) return Status(StatusCode::kNonFinite, "path goal is not finite");
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  if (!s.map.has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  std::vector<uint8_t> flags;
  const map::CellRect rect = s.FieldWindow({goal});
  const map::CellIndex goal_cell = s.geometry().WorldToCell(goal.x(), goal.y());
  if (!rect.Contains(goal_cell)) {
    return Status(StatusCode::kNotReady, "path goal is outside the global map window");
  }
  INTENTNAV_RETURN_IF_ERROR(s.LoadPlanner(rect, &flags));
  std::vector<map::CellIndex> cells;
  double length = 0.0;
  INTENTNAV_RETURN_IF_ERROR(s.planner.PlanPath(s.map.agent_cell(), goal_cell, &cells, &length));
  std::vector<Eigen::Vector2d> out;
  out.reserve(cells.size() + 1);
  out.push_back(s.Agent());
  for (std::size_t i = 1; i < cells.size(); ++i) out.push_back(s.geometry().CellCentre(cells[i]));
  // The footprint along the path (FCL): cut before the first colliding pose. Poses within
  // kStartSlack of the agent are not checked: the robot is already there (hugging a wall it
  // grazes), and cutting them would leave it with no way out.
  INTENTNAV_RETURN_IF_ERROR(
      s.footprint.SetMap(flags.data(), rect, s.options.map.resolution, false));
  std::size_t skip = 1;
  while (skip < out.size() && (out[skip] - out[0]).norm() < kStartSlack) ++skip;
  if (skip < out.size()) {
    std::vector<Eigen::Vector2d> rest(out.begin() + static_cast<std::ptrdiff_t>(skip - 1),
                                      out.end());
    int first = -1;
    INTENTNAV_RETURN_IF_ERROR(s.footprint.FirstCollision(rest, &first));
    if (first >= 0) {
      const std::size_t keep = std::max<std::size_t>(2, skip - 1 + static_cast<std::size_t>(first));
      if (keep < out.size()) out.resize(keep);
    }
  }
  *path = std::move(out);
  return Status::Ok();
}

Status Navigator::MarkCollision(const Eigen::Vector2d& position, double yaw) {
  if (!position.allFinite() || !std::isfinite(yaw))
    return Status(StatusCode::kNonFinite, "collision pose is not finite");
  if (position.cwiseAbs().maxCoeff() > kMaxAbsPosition)
    return Status(StatusCode::kInvalidArgument, "collision pose is farther than 1e6 m");
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  if (!s.map.has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  // A strip one robot radius to each side, from just past the radius to one cell beyond.
  const double r = s.options.planner.robot_radius, res = s.options.map.resolution;
  const Eigen::Vector2d ahead(std::cos(yaw), std::sin(yaw)), side(-ahead.y(), ahead.x());
  for (double d = r + 0.5 * res; d <= r + 2.0 * res + 1e-9; d += 0.5 * res) {
    for (double w = -r; w <= r + 1e-9; w += 0.5 * res) {
      const Eigen::Vector2d p = position + d * ahead + w * side;
      const map::CellIndex c = s.geometry().WorldToCell(p.x(), p.y());
      const uint8_t before = s.map.grid().Get(c);
      if (before & map::kOccupied) continue;
      s.map.grid().Set(c, before | map::kOccupied | map::kExplored);
      s.bump_cells.push_back(c);
    }
  }
  // Bounded: the oldest marks beyond the cap are kept as obstacles for good.
  while (s.bump_cells.size() > kMaxBumpCells) s.bump_cells.pop_front();
  s.map_dirty = true;
  return Status::Ok();
}

Status Navigator::FootprintCollides(const Eigen::Vector2d& position, double yaw,
                                    bool* collides) const {
  if (collides == nullptr) return Status(StatusCode::kNullArgument, "collision output is NULL");
  if (!position.allFinite() || !std::isfinite(yaw))
    return Status(StatusCode::kNonFinite, "footprint pose is not finite");
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  if (!s.map.has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  const map::CellIndex c = s.geometry().WorldToCell(position.x(), position.y());
  const map::CellRect rect = Around(c, 64);
  std::vector<uint8_t> flags(rect.area());
  s.map.ReadFlags(rect, flags.data(), static_cast<std::size_t>(rect.cols));
  INTENTNAV_RETURN_IF_ERROR(
      s.footprint.SetMap(flags.data(), rect, s.options.map.resolution, false));
  return s.footprint.Collides(position, yaw, collides);
}

SelectorStats Navigator::selector_stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  SelectorStats st = impl_->stats;
  st.late_answers = impl_->counters->late_answers.load();
  st.hung_workers = impl_->counters->hung_workers.load();
  return st;
}

LatencyReport Navigator::Latency() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return impl_->latency.Report();
}

void Navigator::ResetLatency() {
  std::lock_guard<std::mutex> lock(mutex_);
  impl_->latency.Reset();
}

std::size_t Navigator::map_memory_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return impl_->map.grid().memory_bytes();
}

std::size_t Navigator::memory_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Impl& s = *impl_;
  return s.map.grid().memory_bytes() + s.memory.bytes() +
         s.trajectory.size() * sizeof(Eigen::Vector2d) + s.poses.size() * sizeof(StampedPose) +
         s.bump_cells.size() * sizeof(map::CellIndex) + s.depth_m.capacity() * sizeof(float) +
         s.rgb.total() * s.rgb.elemSize();
}

}  // namespace intentnav::runtime
