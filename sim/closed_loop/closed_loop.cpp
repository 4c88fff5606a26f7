#include "intentnav/sim/closed_loop/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>

#include "intentnav/map/depth_image.h"
#include "intentnav/sim/closed_loop/sensor_feed.h"

namespace intentnav::sim {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

Action ToSimAction(planning::DiscreteAction a) {
  switch (a) {
    case planning::DiscreteAction::kStop:
      return Action::kStop;
    case planning::DiscreteAction::kMoveForward:
      return Action::kMoveForward;
    case planning::DiscreteAction::kTurnLeft:
      return Action::kTurnLeft;
    case planning::DiscreteAction::kTurnRight:
      return Action::kTurnRight;
  }
  return Action::kStop;
}

// Copies `src` (any window) into a mask over `window`; cells outside `src` are 0.
planning::GridMask Resample(const planning::GridMask& src, const map::CellRect& window) {
  planning::GridMask out;
  out.window = window;
  out.resolution = src.resolution;
  out.cells.assign(window.area(), 0);
  const int32_t r0 = std::max(window.row0, src.window.row0);
  const int32_t r1 = std::min(window.row0 + window.rows, src.window.row0 + src.window.rows);
  const int32_t c0 = std::max(window.col0, src.window.col0);
  const int32_t c1 = std::min(window.col0 + window.cols, src.window.col0 + src.window.cols);
  for (int32_t r = r0; r < r1; ++r) {
    const uint8_t* s = src.cells.data() +
                       static_cast<std::size_t>(r - src.window.row0) * src.window.cols +
                       (c0 - src.window.col0);
    uint8_t* d = out.cells.data() + static_cast<std::size_t>(r - window.row0) * window.cols +
                 (c0 - window.col0);
    if (c1 > c0) std::copy(s, s + (c1 - c0), d);
  }
  return out;
}

}  // namespace

Status ValidateClosedLoopOptions(const ClosedLoopOptions& o) {
  if (o.camera.width < 16 || o.camera.height < 16 || o.camera.width > 8192 ||
      o.camera.height > 8192)
    return Status(StatusCode::kInvalidArgument, "camera size must be in [16, 8192] pixels");
  if (!(o.camera.hfov > 0.1 && o.camera.hfov < 3.0))
    return Status(StatusCode::kInvalidArgument, "camera hfov must be in (0.1, 3.0) rad");
  if (!std::isfinite(o.camera.mount_height) || o.camera.mount_height <= 0.0)
    return Status(StatusCode::kInvalidArgument, "camera mount height must be positive");
  if (!(o.camera.clip.min_depth > 0.0 && o.camera.clip.max_depth > o.camera.clip.min_depth))
    return Status(StatusCode::kInvalidArgument, "depth clip must satisfy 0 < min < max");
  if (!(o.step_seconds > 0.0 && o.step_seconds <= 10.0))
    return Status(StatusCode::kInvalidArgument, "step_seconds must be in (0, 10] s");
  if (!(o.decision_timeout > 0.0 && o.decision_timeout <= 60.0))
    return Status(StatusCode::kInvalidArgument, "decision_timeout must be in (0, 60] s");
  if (!(o.actions.forward_step > 0.0) || !(o.actions.turn_angle > 0.0))
    return Status(StatusCode::kInvalidArgument, "action steps must be positive");
  return Status::Ok();
}

uint32_t EpisodeSeed(uint32_t seed, const std::string& episode_id) {
  uint32_t h = 2166136261u;
  for (char c : episode_id) h = (h ^ static_cast<uint8_t>(c)) * 16777619u;
  // One round of a 32-bit mixer so nearby seeds give unrelated streams.
  uint32_t x = h ^ (seed * 0x9e3779b9u);
  x ^= x >> 16;
  x *= 0x85ebca6bu;
  x ^= x >> 13;
  x *= 0xc2b2ae35u;
  x ^= x >> 16;
  return x;
}

Status ExploredMask(const runtime::Navigator& navigator, planning::GridMask* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "mask output is NULL");
  map::CellRect rect;
  INTENTNAV_RETURN_IF_ERROR(navigator.Window(runtime::MapWindow::kGlobal, &rect));
  planning::GridMask m;
  m.window = rect;
  m.resolution = navigator.resolution();
  m.cells.resize(rect.area());
  INTENTNAV_RETURN_IF_ERROR(navigator.ReadLayer(runtime::MapWindow::kGlobal, map::Layer::kExplored,
                                                m.cells.data(),
                                                static_cast<std::size_t>(rect.cols)));
  *out = std::move(m);
  return Status::Ok();
}

Status ScoreClosedLoopEpisode(const WorldGrid& grid, const Episode& episode,
                              const Trajectory& trajectory, const planning::GridMask* explored,
                              EpisodeMetrics* metrics) {
  if (metrics == nullptr) return Status(StatusCode::kNullArgument, "metrics output is NULL");
  planning::GeodesicField field;
  INTENTNAV_RETURN_IF_ERROR(GoalField(grid, episode, &field));
  std::vector<Eigen::Vector2d> vps;
  for (const GoalInstance& g : episode.goals)
    vps.insert(vps.end(), g.view_points.begin(), g.view_points.end());
  planning::GridMask reachable, explored_here;
  CoverageMasks coverage;
  if (explored != nullptr) {
    planning::GeodesicField from_start(planning::NoCornerCutting());
    INTENTNAV_RETURN_IF_ERROR(
        from_start.ComputeFromWorld(grid.navigable, {episode.start_position}));
    reachable = from_start.ReachableMask();
    explored_here = Resample(*explored, reachable.window);
    coverage.reachable = &reachable;
    coverage.explored = &explored_here;
  }
  return EvaluateEpisode(trajectory, vps, field, EpisodeMetricsOptions{}, metrics,
                         explored != nullptr ? &coverage : nullptr);
}

namespace {

// What the loop carries from one action to the next besides the agent's state.
struct LoopState {
  uint64_t last_decision = 0;
  bool target_available = false;  // the last applied decision offered the target
  bool target_chosen = false;     // and chose it
  EpisodeEndFacts end;            // what the failure taxonomy needs, as of the last action
};

// The start state as the first step of the recording and the trajectory (Habitat's dummy
// STOP).
void RecordStart(const Episode& episode, const AgentState& state, ClosedLoopResult* res) {
  res->recorded.episode_id = episode.episode_id;
  res->recorded.scene_id = episode.scene_id;
  res->recorded.object_category = episode.object_category;
  res->recorded.steps.push_back({Action::kStop, state, std::nullopt});
  TrajectoryStep first;
  first.x = state.position.x();
  first.y = state.position.y();
  first.yaw = state.yaw;
  first.action = Action::kStop;
  first.target_available = false;
  res->trajectory.steps.push_back(first);
}

// Renders the frame at the true state and feeds it to the navigator at sim time t; *believed
// is the pose the navigator was given. With track_explored_area, the explored area after the
// frame goes on the trajectory's last step.
Status Observe(runtime::Navigator* nav, HouseWorld* world, const ClosedLoopOptions& o,
               const map::PinholeIntrinsics& k, const AgentState& truth, double t, SensorFeed* feed,
               AgentState* believed, ClosedLoopResult* res) {
  double ms = 0.0;
  INTENTNAV_RETURN_IF_ERROR(FeedSensors(nav, world, o.camera, k, o.detector, o.depth_noise,
                                        o.pose_noise, truth, std::nullopt, t, feed, believed, &ms));
  res->render_ms.push_back(ms);
  if (o.track_explored_area) {
    double area = 0.0;
    INTENTNAV_RETURN_IF_ERROR(ExploredArea(*nav, &feed->scratch, &area));
    res->trajectory.steps.back().explored_area = area;
  }
  return Status::Ok();
}

// Update(); WaitForDecision(); Update() again, so runs are deterministic. A newly applied
// decision is counted, with whether it offered and chose the target.
Status Decide(runtime::Navigator* nav, double decision_timeout, double t, runtime::UpdateResult* u,
              LoopState* loop, ClosedLoopResult* res) {
  INTENTNAV_RETURN_IF_ERROR(nav->Update(t, u));
  const Status w = nav->WaitForDecision(decision_timeout);
  if (w.code() == StatusCode::kTimeout) {
    ++res->decision_timeouts;
  } else {
    INTENTNAV_RETURN_IF_ERROR(w);
  }
  INTENTNAV_RETURN_IF_ERROR(nav->Update(t, u));
  if (u->decision != loop->last_decision) {
    loop->last_decision = u->decision;
    ++res->decisions;
    runtime::DecisionRecord rec;
    if (nav->LastDecision(&rec).ok()) {
      loop->target_available = false;
      loop->target_chosen = false;
      for (std::size_t c = 0; c < rec.candidates.size(); ++c) {
        if (rec.candidates[c].type != policy::CandidateType::kTarget) continue;
        loop->target_available = true;
        loop->target_chosen = rec.chosen == static_cast<int32_t>(c);
      }
    }
  }
  if (nav->target().has_value()) res->target_accepted = true;
  return Status::Ok();
}

// The action of step i: STOP once the navigator has stopped, else the action filter's, else the
// follower's (which may ask the navigator for a new decision), from the believed pose.
Status ChooseAction(runtime::Navigator* nav, runtime::WaypointFollower* follower,
                    const ClosedLoopOptions& o, const runtime::UpdateResult& u,
                    const AgentState& truth, const AgentState& believed, int32_t i,
                    ClosedLoopResult* res, Action* action) {
  const bool stopped =
      u.state == runtime::NavState::kStop || u.state == runtime::NavState::kExhausted;
  std::optional<Action> taken;
  if (!stopped && o.action_filter) taken = o.action_filter(truth, i);
  Action a = Action::kStop;
  if (taken.has_value()) {
    a = *taken;
  } else {
    planning::DiscreteAction da = planning::DiscreteAction::kStop;
    runtime::FollowOutcome outcome = runtime::FollowOutcome::kMoving;
    INTENTNAV_RETURN_IF_ERROR(
        follower->NextAction(u, believed.position, believed.yaw, &da, &outcome));
    if (follower->wants_new_decision()) {
      INTENTNAV_RETURN_IF_ERROR(nav->RequestDecision(true));
      ++res->forced_decisions;
    }
    a = ToSimAction(da);
  }
  if (stopped) a = Action::kStop;
  *action = a;
  return Status::Ok();
}

// Applies the action to the sim agent and records the step, with the waypoint followed as the
// intent and the last decision's target flags.
Status TakeAction(const Agent& agent, Action a, const runtime::UpdateResult& u,
                  const LoopState& loop, AgentState* state, ClosedLoopResult* res) {
  bool collided = false;
  INTENTNAV_RETURN_IF_ERROR(agent.Step(a, state, &collided));
  res->collisions += collided ? 1 : 0;
  std::optional<Eigen::Vector2d> intent;
  if (u.has_waypoint) intent = u.waypoint.position;
  res->recorded.steps.push_back({a, *state, intent});
  TrajectoryStep ts;
  ts.x = state->position.x();
  ts.y = state->position.y();
  ts.yaw = state->yaw;
  ts.action = a;
  ts.target_available = loop.target_available;
  ts.target_chosen = loop.target_available && loop.target_chosen;
  res->trajectory.steps.push_back(ts);
  ++res->actions;
  return Status::Ok();
}

// Every state needs its explored area (RRR); a state left unobserved by an error or by the
// loop's end inherits the last measurement.
void FillExploredArea(Trajectory* trajectory) {
  std::optional<double> last;
  for (TrajectoryStep& ts : trajectory->steps) {
    if (ts.explored_area.has_value()) {
      last = ts.explored_area;
    } else {
      ts.explored_area = last.value_or(0.0);
    }
  }
}

// Scores the episode against the world's ground truth and classifies how it ended.
Status ScoreAndClassify(runtime::Navigator* nav, const WorldGrid& grid, const Episode& episode,
                        EpisodeEndFacts end, ClosedLoopResult* res) {
  planning::GridMask explored;
  INTENTNAV_RETURN_IF_ERROR(ExploredMask(*nav, &explored));
  INTENTNAV_RETURN_IF_ERROR(
      ScoreClosedLoopEpisode(grid, episode, res->trajectory, &explored, &res->metrics));
  end.success = res->metrics.success;
  end.navigator_error = !res->navigator_error.ok();
  end.final_view_point_distance = res->metrics.final_view_point_distance;
  // A diagnosis that fails (no pose yet) leaves the counts at zero; it never fails the run.
  (void)nav->Diagnose(&end.search);
  res->outcome = ClassifyEpisodeEnd(end);
  return Status::Ok();
}

}  // namespace

Status RunClosedLoopEpisode(runtime::Navigator* nav, HouseWorld* world, const Episode& episode,
                            const ClosedLoopOptions& o, ClosedLoopResult* out,
                            const ClosedLoopObserver& observer) {
  if (nav == nullptr || world == nullptr || out == nullptr)
    return Status(StatusCode::kNullArgument, "navigator, world or output is NULL");
  if (world->seed() != episode.house_seed)
    return Status(
        StatusCode::kInvalidArgument,
        "episode " + episode.episode_id + " is not in house " + std::to_string(world->seed()));
  INTENTNAV_RETURN_IF_ERROR(ValidateClosedLoopOptions(o));
  const auto wall0 = Clock::now();
  const WorldGrid& grid = world->grid();
  const Agent agent(&grid, o.actions);
  const uint32_t seed = EpisodeSeed(o.seed, episode.episode_id);
  const map::PinholeIntrinsics k =
      map::IntrinsicsFromHfov(o.camera.width, o.camera.height, o.camera.hfov);

  INTENTNAV_RETURN_IF_ERROR(nav->Reset());
  INTENTNAV_RETURN_IF_ERROR(nav->SetGoal(episode.object_category));
  runtime::WaypointFollower follower(nav, o.follower);

  ClosedLoopResult res;
  AgentState state{episode.start_position, episode.start_yaw};
  RecordStart(episode, state, &res);
  LoopState loop;
  SensorFeed feed{RenderedFrame{}, {}, std::mt19937(seed), std::mt19937(seed ^ 0x5bd1e995u)};

  // A navigator error ends the episode where it happened (the robot stops; scored as is).
#define INTENTNAV_NAV_CALL(expr)         \
  if (Status _s = (expr); !_s.ok()) {    \
    res.navigator_error = std::move(_s); \
    break;                               \
  }
  for (int32_t i = 0;; ++i) {
    const double t = i * o.step_seconds;
    AgentState believed;
    INTENTNAV_NAV_CALL(Observe(nav, world, o, k, state, t, &feed, &believed, &res));
    if (i >= episode.max_actions) {  // the last observation only measures explored area
      loop.end.budget_spent = true;
      break;
    }
    runtime::UpdateResult u;
    INTENTNAV_NAV_CALL(Decide(nav, o.decision_timeout, t, &u, &loop, &res));
    Action a = Action::kStop;
    INTENTNAV_NAV_CALL(ChooseAction(nav, &follower, o, u, state, believed, i, &res, &a));
    res.final_state = u.state;
    loop.end.final_state = u.state;
    loop.end.following_target = u.has_waypoint && u.waypoint.is_target;

    const AgentState before = state;
    INTENTNAV_RETURN_IF_ERROR(TakeAction(agent, a, u, loop, &state, &res));
    if (observer) {
      ClosedLoopStepView v{i, t, &feed.frame, &before, &state, a, &u, nav};
      observer(v);
    }
    if (a == Action::kStop) break;  // STOP does not move: the last measurement holds
  }
#undef INTENTNAV_NAV_CALL
  if (o.track_explored_area) FillExploredArea(&res.trajectory);
  INTENTNAV_RETURN_IF_ERROR(ScoreAndClassify(nav, grid, episode, loop.end, &res));
  res.wall_seconds = MsSince(wall0) / 1000.0;
  *out = std::move(res);
  return Status::Ok();
}

}  // namespace intentnav::sim
