#include "intentnav/sim/closed_loop/velocity_loop.h"

#include <chrono>
#include <cmath>
#include <optional>

#include "intentnav/sim/closed_loop/sensor_feed.h"

namespace intentnav::sim {

Status ValidateVelocityLoopOptions(const VelocityLoopOptions& o) {
  ClosedLoopOptions c;
  c.camera = o.camera;
  c.decision_timeout = o.decision_timeout;
  INTENTNAV_RETURN_IF_ERROR(ValidateClosedLoopOptions(c));
  if (!(o.control_period > 0.0 && o.control_period <= 0.5))
    return Status(StatusCode::kInvalidArgument, "control_period must be in (0, 0.5] s");
  if (!(o.sensor_period >= o.control_period && o.sensor_period <= 5.0))
    return Status(StatusCode::kInvalidArgument, "sensor_period must be in [control_period, 5] s");
  if (!(o.max_seconds > 0.0 && o.max_seconds <= 7200.0))
    return Status(StatusCode::kInvalidArgument, "max_seconds must be in (0, 7200] s");
  if (!(o.profile.rate_hz > 0.0))
    return Status(StatusCode::kInvalidArgument, "profile rate_hz must be positive");
  return Status::Ok();
}

Status RunVelocityEpisode(runtime::Navigator* nav, HouseWorld* world, const Episode& episode,
                          const VelocityLoopOptions& o, RobotLink* link, VelocityLoopResult* out,
                          const VelocityLoopObserver& observer) {
  if (nav == nullptr || world == nullptr || link == nullptr || out == nullptr)
    return Status(StatusCode::kNullArgument, "navigator, world, link or output is NULL");
  if (world->seed() != episode.house_seed)
    return Status(
        StatusCode::kInvalidArgument,
        "episode " + episode.episode_id + " is not in house " + std::to_string(world->seed()));
  INTENTNAV_RETURN_IF_ERROR(ValidateVelocityLoopOptions(o));
  const auto wall0 = std::chrono::steady_clock::now();
  const Agent agent(&world->grid());
  const uint32_t seed = EpisodeSeed(o.seed, episode.episode_id);
  const map::PinholeIntrinsics k =
      map::IntrinsicsFromHfov(o.camera.width, o.camera.height, o.camera.hfov);
  SensorFeed feed{RenderedFrame{}, {}, std::mt19937(seed), std::mt19937(seed ^ 0x5bd1e995u)};

  INTENTNAV_RETURN_IF_ERROR(nav->Reset());
  INTENTNAV_RETURN_IF_ERROR(nav->SetGoal(episode.object_category));
  AgentState truth{episode.start_position, episode.start_yaw};
  INTENTNAV_RETURN_IF_ERROR(link->Begin(truth, 0.0));

  VelocityLoopResult res;
  const auto record = [&](Action action) {
    TrajectoryStep ts;
    ts.x = truth.position.x();
    ts.y = truth.position.y();
    ts.yaw = truth.yaw;
    ts.action = action;
    res.trajectory.steps.push_back(ts);
  };
  record(Action::kStop);  // Habitat's dummy first step

  runtime::UpdateResult update;
  AgentState believed = truth;
  uint64_t last_decision = 0;
  const int64_t ticks_per_frame =
      std::max<int64_t>(1, std::llround(o.sensor_period / o.control_period));
  const int64_t max_ticks = std::llround(o.max_seconds / o.control_period);
  bool stopped = false;
  for (int64_t tick = 0; tick <= max_ticks && !stopped; ++tick) {
    const double now = tick * o.control_period;
    bool fresh = false;
    if (tick % ticks_per_frame == 0) {
      AgentState estimate;
      const bool has_estimate = link->PoseEstimate(&estimate);
      if (has_estimate) {
        res.max_pose_error =
            std::max(res.max_pose_error, (estimate.position - truth.position).norm());
      }
      Status s =
          FeedSensors(nav, world, o.camera, k, o.detector, DepthNoiseOptions{}, PoseNoiseOptions{},
                      truth, has_estimate ? std::optional<AgentState>(estimate) : std::nullopt, now,
                      &feed, &believed, nullptr);
      if (s.ok()) s = nav->Update(now, &update);
      if (s.ok()) {
        Status w = nav->WaitForDecision(o.decision_timeout);
        if (!w.ok() && w.code() != StatusCode::kTimeout) s = w;
      }
      if (s.ok()) s = nav->Update(now, &update);
      if (!s.ok()) {
        res.navigator_error = s;
        break;
      }
      ++res.frames;
      fresh = true;
      if (update.decision != last_decision) {
        last_decision = update.decision;
        ++res.decisions;
      }
      if (nav->target().has_value()) res.target_accepted = true;
      res.final_state = update.state;
      if (o.track_explored_area && !res.trajectory.steps.empty()) {
        double area = 0.0;
        if (ExploredArea(*nav, &feed.scratch, &area).ok())
          res.trajectory.steps.back().explored_area = area;
      }
      if (observer) observer(now, truth, update, feed.frame, nav);
      if (update.state == runtime::NavState::kStop ||
          update.state == runtime::NavState::kExhausted) {
        stopped = true;
      }
    }
    if (Status s = link->Control(update, fresh, believed, now); !s.ok()) {
      res.navigator_error = s;
      break;
    }
    if (stopped) break;
    BodyVelocity v;
    if (Status s = link->Advance(now, o.control_period, &v); !s.ok()) {
      res.navigator_error = s;
      break;
    }
    const Eigen::Vector2d before = truth.position;
    bool collided = false;
    INTENTNAV_RETURN_IF_ERROR(
        agent.StepVelocity(o.profile, v.vx, v.vy, v.wz, o.control_period, &truth, &collided));
    res.path_length += (truth.position - before).norm();
    if (collided) {
      ++res.blocked_ticks;
      link->Blocked();
    }
    if ((tick + 1) % ticks_per_frame == 0) record(Action::kMoveForward);
  }
  // The final state: STOP only when the navigator itself stopped at its target.
  record(res.final_state == runtime::NavState::kStop ? Action::kStop : Action::kMoveForward);
  if (o.track_explored_area) {
    std::optional<double> last;
    for (TrajectoryStep& ts : res.trajectory.steps) {
      if (ts.explored_area.has_value()) {
        last = ts.explored_area;
      } else {
        ts.explored_area = last.value_or(0.0);
      }
    }
  }
  res.sim_seconds = static_cast<double>(res.frames) * o.sensor_period;
  planning::GridMask explored;
  INTENTNAV_RETURN_IF_ERROR(ExploredMask(*nav, &explored));
  INTENTNAV_RETURN_IF_ERROR(
      ScoreClosedLoopEpisode(world->grid(), episode, res.trajectory, &explored, &res.metrics));
  res.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  *out = std::move(res);
  return Status::Ok();
}

}  // namespace intentnav::sim
