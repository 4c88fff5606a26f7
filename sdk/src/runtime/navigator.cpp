#include "intentnav/runtime/navigator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "intentnav/config/echo.h"
#include "intentnav/config/yaml_config.h"
#include "intentnav/core/log.h"
#include "intentnav/runtime/map_ingest.h"

namespace intentnav::runtime {

namespace {

using Clock = LatencyClock;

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

// The parts (see navigator.h) and what ties them together: the goal, the decision records and
// the selectors. Every member is guarded by Navigator::mutex_.
struct Navigator::Impl {
  Impl(const NavigatorOptions& o, std::shared_ptr<policy::Selector> baseline_selector,
       std::shared_ptr<policy::Selector> fallback)
      : options(o),
        ingest(options),
        search(options),
        memory(o.memory),
        verifier(o.target),
        loop(options),
        worker(o.selection.timeout, o.selection.seed, std::move(fallback)),
        baseline(std::move(baseline_selector)) {}

  NavigatorOptions options;
  MapIngest ingest;
  SearchSpace search;
  candidates::VisualMemory memory;
  target::TargetVerifier verifier;
  DecisionLoop loop;
  SelectionWorker worker;
  std::shared_ptr<policy::Selector> baseline, plugin;

  std::string goal;
  uint64_t epoch = 0;  // bumps on SetGoal/Reset so stale selections are discarded
  uint64_t next_decision = 1;
  DecisionRecord last;  // the latest requested decision (probabilities once resolved)
  bool has_last = false;
  uint64_t followed = 0;           // decision whose waypoint is followed
  bool followed_fallback = false;  // ... made by the fallback
  WaypointCallback callback;
  LatencyStats latency;

  map::BevMap& map() { return ingest.map(); }

  Status RefreshFrontiers() {
    const bool birth = ingest.has_rgb() && !goal.empty();
    return search.Refresh(map(), birth ? &ingest.rgb() : nullptr, ingest.rgb_stamp(), &memory,
                          &latency);
  }

  // Builds the candidate set, render and prompt of a decision and hands it to the worker;
  // recovers first when it would exhaust the search.
  Status RequestDecision(double now, Trigger trigger, bool* queued) {
    INTENTNAV_RETURN_IF_ERROR(BuildDecision(now, trigger, queued));
    if (!loop.Exhausts(*queued, trigger) || !search.Recover(&map())) return Status::Ok();
    INTENTNAV_RETURN_IF_ERROR(RefreshFrontiers());
    return BuildDecision(now, trigger, queued);
  }

  Status BuildDecision(double now, Trigger trigger, bool* queued) {
    *queued = false;
    const auto t0 = Clock::now();
    const std::vector<frontier::Frontier>& frontiers = search.frontiers();
    // A held-back target is still offered when there is nothing else to choose.
    const std::optional<target::TargetHypothesis> tgt =
        !loop.TargetHeldBack(now) || frontiers.empty() ? verifier.target() : std::nullopt;
    std::vector<candidates::Candidate> cands;
    bool has_field = false;
    INTENTNAV_RETURN_IF_ERROR(search.ReachableCandidates(
        map(), ingest.trajectory(), frontiers, tgt ? std::optional(tgt->waypoint) : std::nullopt,
        &cands, &has_field));
    if (cands.empty()) {
      if (LogEnabled(LogLevel::kInfo)) {
        Log(LogLevel::kInfo,
            "navigator: no reachable candidate: " + std::to_string(frontiers.size()) +
                " frontiers (" + std::to_string(search.given_up()) + " blacklisted points), " +
                (has_field ? "distance field ok" : "agent cell not traversable"));
      }
      latency.Add(LatencyModule::kCycle, MsSince(t0));
      return Status::Ok();
    }
    const std::shared_ptr<policy::Selector> selector = plugin ? plugin : baseline;
    INTENTNAV_RETURN_IF_ERROR(worker.EnsureStarted());
    DecisionContext ctx;
    ctx.options = &options;
    ctx.goal = &goal;
    ctx.map = &map();
    ctx.trajectory = &ingest.trajectory();
    ctx.memory = &memory;
    ctx.selector = selector.get();
    ctx.followed = loop.waypoint();
    auto input = std::make_shared<policy::SelectorInput>();
    DecisionRecord rec;
    INTENTNAV_RETURN_IF_ERROR(BuildSelectorInput(ctx, std::move(cands), next_decision, now, trigger,
                                                 input.get(), &rec, &latency));
    INTENTNAV_RETURN_IF_ERROR(worker.Submit(rec.id, epoch, now, selector, std::move(input)));
    ++next_decision;
    last = std::move(rec);
    has_last = true;
    *queued = true;
    latency.Add(LatencyModule::kCycle, MsSince(t0));
    return Status::Ok();
  }

  // Collects the worker's answer and, when it settles the latest decision, follows it.
  Status Resolve(double now, bool* applied, std::vector<WaypointEvent>* events) {
    *applied = false;
    PendingDecision pending;
    pending.epoch = epoch;
    pending.exists = has_last;
    pending.id = last.id;
    pending.candidates = last.candidates.size();
    SelectionOutcome out;
    const Status status = worker.Resolve(now, pending, &out, &latency);
    if (out.failed) last.failure = out.failure;
    if (!out.decided) return status;
    const candidates::Candidate& c = last.candidates[static_cast<std::size_t>(out.chosen)];
    Waypoint w;
    w.position = c.world;
    w.is_target = c.type == policy::CandidateType::kTarget;
    INTENTNAV_RETURN_IF_ERROR(loop.ApplyDecision(now, w));
    last.probabilities = std::move(out.probabilities);
    last.chosen = out.chosen;
    last.selector = out.selector;
    last.fallback = out.by_fallback;
    last.failure = out.failure;
    followed = last.id;
    followed_fallback = out.by_fallback;
    *applied = true;
    events->push_back({WaypointEventKind::kNewWaypoint, now, w, last.id});
    return Status::Ok();
  }

  // At the target's waypoint but farther than target.approach_distance from the object: the
  // waypoint was placed on the map as seen from afar. Before stopping, move it to a navigable
  // point nearer the object on the current map, if there is one (then the robot goes on).
  void ApproachTarget(double now, const Eigen::Vector2d& agent,
                      std::vector<WaypointEvent>* events) {
    const std::optional<target::TargetHypothesis>& t = verifier.target();
    const std::optional<Waypoint>& w = loop.waypoint();
    if (!t || !w || !w->is_target || options.target.approach_distance <= 0.0) return;
    if ((agent - t->object.head<2>()).norm() <= options.target.approach_distance) return;
    SearchSpace::TargetReach reach;
    const bool moved = verifier.Approach(
        agent, [&](double x, double y) { return search.TargetReachable(map(), x, y, &reach); });
    if (!moved) return;
    loop.scheduler().MoveWaypoint(verifier.target()->waypoint);
    events->push_back({WaypointEventKind::kNewWaypoint, now, *loop.waypoint(), followed});
    if (LogEnabled(LogLevel::kInfo)) {
      const double d = (verifier.target()->waypoint - t->object.head<2>()).norm();
      Log(LogLevel::kInfo, "navigator: target waypoint moved nearer the object (" +
                               std::to_string(d) + " m from it)");
    }
  }

  // The decision due now, if any, requested; exhausts the search when nothing is reachable.
  Status Decide(double now, const Eigen::Vector2d& agent, UpdateResult* r,
                std::vector<WaypointEvent>* events) {
    Trigger trigger = Trigger::kNone;
    INTENTNAV_RETURN_IF_ERROR(loop.DueTrigger(now, agent, worker.in_flight(), &trigger));
    if (trigger == Trigger::kNone) return Status::Ok();
    bool queued = false;
    INTENTNAV_RETURN_IF_ERROR(RequestDecision(now, trigger, &queued));
    r->trigger = trigger;
    loop.OnDecisionRequested(queued, trigger, now, events);
    return Status::Ok();
  }

  void FillResult(UpdateResult* r) const {
    const std::optional<Waypoint>& w = loop.waypoint();
    r->has_waypoint = w.has_value() && loop.state() != SearchState::kExhausted;
    if (w) r->waypoint = *w;
    r->decision = followed;
    r->fallback = followed != 0 && followed_fallback;
    r->candidates = has_last ? static_cast<int32_t>(last.candidates.size()) : 0;
    switch (loop.state()) {
      case SearchState::kIdle:
        r->state = NavState::kIdle;
        break;
      case SearchState::kSweeping:
        r->state = NavState::kSweeping;
        break;
      case SearchState::kDeciding:
        r->state = NavState::kDeciding;
        break;
      case SearchState::kNavigating:
        r->state = NavState::kNavigating;
        break;
      case SearchState::kStopped:
        r->state = NavState::kStop;
        break;
      case SearchState::kExhausted:
        r->state = NavState::kExhausted;
        break;
    }
  }
};

Navigator::Navigator(const NavigatorOptions& options) : options_(options) {}

Navigator::~Navigator() {
  // Without mutex_: a running selector may call back into the navigator (the C plug-in reads
  // LastDecision), and every part is still alive while the worker waits for it.
  if (impl_) impl_->worker.Shutdown();
}

Status Navigator::Create(const NavigatorOptions& options, std::unique_ptr<Navigator>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "output navigator is NULL");
  INTENTNAV_RETURN_IF_ERROR(config::ValidateNavigatorOptions(options));
  INTENTNAV_RETURN_IF_ERROR(planning::FootprintChecker::Validate(options.footprint));
  std::unique_ptr<policy::Selector> baseline;
  INTENTNAV_RETURN_IF_ERROR(policy::MakeSelector(options.selection.selector, options.selection.seed,
                                                 options.selection.model,
                                                 options.selection.module_options, &baseline));
  std::unique_ptr<policy::Selector> fallback;
  if (options.selection.fallback != "none") {
    INTENTNAV_RETURN_IF_ERROR(
        policy::MakeSelector(options.selection.fallback, options.selection.seed, &fallback));
  }
  std::unique_ptr<Navigator> nav(new Navigator(options));
  nav->impl_ = std::make_unique<Impl>(options, std::move(baseline), std::move(fallback));
  INTENTNAV_RETURN_IF_ERROR(nav->impl_->worker.EnsureStarted());
  *out = std::move(nav);
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------
// Ingest (MapIngest); every map change re-extracts the frontiers at the next use.

Status Navigator::PushPose(double stamp, const Pose3& body_pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  const bool had_agent = s.map().has_agent();
  INTENTNAV_RETURN_IF_ERROR(s.ingest.PushPose(stamp, body_pose));
  s.loop.OnPose(had_agent, YawOf(body_pose));
  s.search.MarkDirty();
  return Status::Ok();
}

Status Navigator::PushDepth(const DepthFrame& frame, map::DepthIntegrationStats* stats) {
  std::lock_guard<std::mutex> lock(mutex_);
  INTENTNAV_RETURN_IF_ERROR(impl_->ingest.PushDepth(frame, stats, &impl_->latency));
  impl_->search.MarkDirty();
  return Status::Ok();
}

Status Navigator::PushLidar(const LidarFrame& frame, map::LidarIntegrationStats* stats) {
  std::lock_guard<std::mutex> lock(mutex_);
  INTENTNAV_RETURN_IF_ERROR(impl_->ingest.PushLidar(frame, stats, &impl_->latency));
  impl_->search.MarkDirty();
  return Status::Ok();
}

Status Navigator::PushRgb(const RgbFrame& frame) {
  INTENTNAV_RETURN_IF_ERROR(MapIngest::CheckRgb(frame));
  std::lock_guard<std::mutex> lock(mutex_);
  return impl_->ingest.PushRgb(frame);
}

Status Navigator::PushDetections(double stamp, const std::vector<target::Detection>& dets) {
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  // Reachability for the navigable shift, loaded only when a frame accepts a target.
  SearchSpace::TargetReach reach;
  const target::ReachableFn reachable = [&](double x, double y) {
    return s.search.TargetReachable(s.map(), x, y, &reach);
  };
  target::TargetEvent event = target::TargetEvent::kNone;
  INTENTNAV_RETURN_IF_ERROR(
      s.ingest.LocateDetections(stamp, !s.goal.empty(), dets, reachable, &s.verifier, &event));
  if (!reach.status.ok()) Log(LogLevel::kWarn, "target reachability: " + reach.status.message());
  if (event == target::TargetEvent::kAccepted) {
    s.loop.OnTargetAccepted();
    if (s.ingest.has_rgb())
      INTENTNAV_RETURN_IF_ERROR(s.memory.RememberTarget(s.ingest.rgb(), stamp));
  } else if (event == target::TargetEvent::kRemoved) {
    s.memory.ClearTarget();
    s.loop.OnTargetRemoved();
  }
  s.ingest.DetectionsAccepted(stamp);
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------
// Episode (DecisionLoop, SelectionWorker)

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
  s.search.OnGoal();
  s.has_last = false;
  s.followed = 0;
  s.followed_fallback = false;
  s.worker.Drop();
  ++s.epoch;
  s.loop.OnGoal(s.map().has_agent(), s.map().has_agent() ? s.ingest.agent_yaw() : 0.0);
  return Status::Ok();
}

Status Navigator::Reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  s.ingest.Reset();
  s.verifier = target::TargetVerifier(s.options.target);
  s.memory.Clear();
  s.goal.clear();
  s.search.OnReset();
  s.loop.OnReset();
  s.has_last = false;
  s.followed = 0;
  s.followed_fallback = false;
  s.worker.Drop();
  s.worker.Reseed(s.options.selection.seed);
  ++s.epoch;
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

// One Update, in stages: time checks; the worker's answer; the frontiers; the sweep; the
// target approach; a decision when one is due; then the state and the result.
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
    if (!s.map().has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
    INTENTNAV_RETURN_IF_ERROR(s.loop.BeginUpdate(now));
    const Eigen::Vector2d agent = s.ingest.agent();
    bool applied = false;
    status = s.Resolve(now, &applied, &events);
    r.new_decision = applied;
    if (status.ok()) status = s.RefreshFrontiers();
    s.loop.AdvanceSweep(now);
    if (status.ok() && s.loop.Arriving(agent)) s.ApproachTarget(now, agent, &events);
    if (status.ok()) status = s.Decide(now, agent, &r, &events);
    if (!status.ok() && status.code() != StatusCode::kSelectorFailed &&
        status.code() != StatusCode::kTimeout)
      return status;
    s.loop.Finish(now, agent, s.followed, &events);
    s.FillResult(&r);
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
  SelectionWorker::Waiter waiter;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    waiter = impl_->worker.waiter();
  }
  // On the worker's channel, not mutex_: ingest and queries go on while this waits.
  return waiter.Wait(timeout);
}

Status Navigator::RequestDecision(bool blacklist_current) {
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  if (s.goal.empty()) return Status(StatusCode::kNotReady, "no goal set");
  const std::optional<Waypoint>& w = s.loop.waypoint();
  if (blacklist_current && w && !w->is_target) s.search.GiveUp(w->position);
  s.loop.RequestDecision(blacklist_current && w && w->is_target);
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------
// Queries (SearchSpace, decision records)

Status Navigator::Window(MapWindow window, map::CellRect* rect) const {
  if (rect == nullptr) return Status(StatusCode::kNullArgument, "window output is NULL");
  if (window != MapWindow::kLocal && window != MapWindow::kGlobal) {
    return Status(StatusCode::kInvalidArgument, "unknown map window");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const map::BevMap& m = impl_->ingest.map();
  if (!m.has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  *rect = window == MapWindow::kLocal ? m.LocalWindow() : m.GlobalWindow();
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
  const map::BevMap& m = impl_->ingest.map();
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
  if (!s.map().has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  s.search.MarkDirty();  // an explicit query always re-extracts
  INTENTNAV_RETURN_IF_ERROR(s.RefreshFrontiers());
  *out = s.search.frontiers();
  return Status::Ok();
}

Status Navigator::Diagnose(SearchDiagnostics* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "diagnostics output is NULL");
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  if (!s.map().has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  SearchDiagnostics d;
  INTENTNAV_RETURN_IF_ERROR(s.search.Diagnose(&s.map(), s.ingest.trajectory(), &d));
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
  return CandidateImageOf(&s.memory, s.last.candidates[static_cast<std::size_t>(index)], rgb);
}

Status Navigator::RenderBev(bool draw_ids, cv::Mat* rgb) const {
  if (rgb == nullptr) return Status(StatusCode::kNullArgument, "image output is NULL");
  std::lock_guard<std::mutex> lock(mutex_);
  const Impl& s = *impl_;
  if (!s.ingest.map().has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  static const std::vector<candidates::Candidate> kNone;
  return RenderSearchBev(s.options, s.ingest.map(), s.ingest.trajectory(),
                         s.has_last ? s.last.candidates : kNone, draw_ids, rgb);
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
  if (!s.map().has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  return s.search.PlanPath(s.map(), goal, path);
}

Status Navigator::MarkCollision(const Eigen::Vector2d& position, double yaw) {
  if (!position.allFinite() || !std::isfinite(yaw))
    return Status(StatusCode::kNonFinite, "collision pose is not finite");
  if (position.cwiseAbs().maxCoeff() > kMaxAbsPosition)
    return Status(StatusCode::kInvalidArgument, "collision pose is farther than 1e6 m");
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  if (!s.map().has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  s.search.MarkCollision(&s.map(), position, yaw);
  return Status::Ok();
}

Status Navigator::FootprintCollides(const Eigen::Vector2d& position, double yaw,
                                    bool* collides) const {
  if (collides == nullptr) return Status(StatusCode::kNullArgument, "collision output is NULL");
  if (!position.allFinite() || !std::isfinite(yaw))
    return Status(StatusCode::kNonFinite, "footprint pose is not finite");
  std::lock_guard<std::mutex> lock(mutex_);
  Impl& s = *impl_;
  if (!s.map().has_agent()) return Status(StatusCode::kNotReady, "no pose received yet");
  return s.search.FootprintCollides(s.map(), position, yaw, collides);
}

SelectorStats Navigator::selector_stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return impl_->worker.stats();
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
  return impl_->ingest.map().grid().memory_bytes();
}

std::size_t Navigator::memory_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Impl& s = *impl_;
  return s.ingest.map().grid().memory_bytes() + s.memory.bytes() + s.ingest.frame_bytes() +
         s.search.bump_bytes();
}

}  // namespace intentnav::runtime
