// ObjectNav episodes of the simulator's C API: a HouseWorld (house, world grid, renderer),
// one of its generated episodes, the agent's true state and trajectory, the simulated
// detector, and the closed loop's scoring. The vendor's program runs the navigator through
// intentnav.h and the robot through this: the same sensor feed as intentnav-sim bench
// (sim/closed_loop/sensor_feed.cpp), without the navigator in the simulator.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "intentnav/core/pose.h"
#include "intentnav/map/depth_image.h"
#include "intentnav/sim/closed_loop/closed_loop.h"
#include "intentnav/sim/closed_loop/house_world.h"
#include "intentnav/sim/episodes/agent.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/world/simulated_detector.h"
#include "sim_capi_internal.h"

using intentnav::Status;
using intentnav::StatusCode;
namespace sim = intentnav::sim;
namespace simcapi = intentnav::sim::capi;

static_assert(static_cast<int>(sim::Action::kMoveForward) == INTENTNAV_ACTION_MOVE_FORWARD,
              "pinned");
static_assert(static_cast<int>(sim::Action::kTurnRight) == INTENTNAV_ACTION_TURN_RIGHT, "pinned");

struct intentnav_sim_episode {
  std::unique_ptr<sim::HouseWorld> world;
  sim::Episode episode;
  sim::SimCamera camera;
  intentnav::map::PinholeIntrinsics k;
  sim::DiscreteActionSpace actions;
  sim::MotionProfile profile;
  sim::DetectorOptions detector;
  double step_seconds = 0.25;
  std::mt19937 detector_rng;
  sim::AgentState state;
  sim::Trajectory trajectory;  // steps[0]: the start (a dummy STOP, Habitat-Web's convention)
  double time = 0.0;
  int32_t collisions = 0;
  bool collided = false, stopped = false;
  sim::RenderedFrame frame;
  std::vector<sim::Detection> detections;
  bool rendered = false;
};

namespace {

// The budget is sim time, max_actions discrete steps' worth: a velocity loop at 50 Hz gets
// the same 125 s a discrete episode has, not 500 ticks (10 s).
bool Done(const intentnav_sim_episode& e) {
  return e.stopped || e.time >= e.episode.max_actions * e.step_seconds - 1e-9;
}

void Record(intentnav_sim_episode* e, sim::Action a, bool collided) {
  sim::TrajectoryStep ts;
  ts.x = e->state.position.x();
  ts.y = e->state.position.y();
  ts.yaw = e->state.yaw;
  ts.action = a;
  e->trajectory.steps.push_back(ts);
  e->collided = collided;
  e->collisions += collided ? 1 : 0;
}

Status ToConfig(const intentnav_sim_episode_config& c, intentnav_sim_episode* e,
                uint32_t* house_seed) {
  uint32_t begin = 0, end = 0;
  INTENTNAV_RETURN_IF_ERROR(sim::SplitSeeds(c.split != nullptr ? c.split : "val", &begin, &end));
  if (c.house_index >= end - begin)
    return Status(StatusCode::kInvalidArgument, "house_index " + std::to_string(c.house_index) +
                                                    " is past the split's " +
                                                    std::to_string(end - begin) + " houses");
  if (c.episodes_per_house < 1 || c.episodes_per_house > 1000)
    return Status(StatusCode::kInvalidArgument, "episodes_per_house must be in [1, 1000]");
  if (c.episode_index >= static_cast<uint32_t>(c.episodes_per_house))
    return Status(StatusCode::kInvalidArgument, "episode_index must be below episodes_per_house");
  switch (c.motion_profile) {
    case INTENTNAV_SIM_WHEELED:
      e->profile = sim::WheeledMecanumProfile();
      break;
    case INTENTNAV_SIM_QUADRUPED:
      e->profile = sim::QuadrupedGo2Profile();
      break;
    case INTENTNAV_SIM_HUMANOID:
      e->profile = sim::HumanoidG1Profile();
      break;
    default:
      return Status(StatusCode::kInvalidArgument,
                    "motion_profile is not WHEELED, QUADRUPED or HUMANOID");
  }
  e->camera.width = c.width;
  e->camera.height = c.height;
  e->camera.hfov = c.hfov;
  e->camera.mount_height = c.camera_height;
  sim::ClosedLoopOptions check;
  check.camera = e->camera;
  INTENTNAV_RETURN_IF_ERROR(sim::ValidateClosedLoopOptions(check));
  e->k = intentnav::map::IntrinsicsFromHfov(c.width, c.height, c.hfov);
  *house_seed = begin + c.house_index;
  return Status::Ok();
}

Status Create(const intentnav_sim_episode_config* c, uint32_t api_version,
              intentnav_sim_episode** out) {
  if (c == nullptr || out == nullptr)
    return Status(StatusCode::kNullArgument, "config or out is NULL");
  *out = nullptr;
  INTENTNAV_RETURN_IF_ERROR(simcapi::CheckVersion(api_version));
  INTENTNAV_RETURN_IF_ERROR(
      simcapi::CheckStructSize(c, offsetof(intentnav_sim_episode_config, seed) + sizeof(uint32_t),
                               "intentnav_sim_episode_config"));
  auto e = std::make_unique<intentnav_sim_episode>();
  uint32_t seed = 0;
  INTENTNAV_RETURN_IF_ERROR(ToConfig(*c, e.get(), &seed));
  const sim::EpisodeOptions options;
  INTENTNAV_RETURN_IF_ERROR(sim::HouseWorld::Create(seed, options.body, &e->world));
  std::vector<sim::Episode> eps;
  // Episode seed 0, as intentnav-sim episodes and bench: the same ids and starts.
  INTENTNAV_RETURN_IF_ERROR(
      sim::GenerateEpisodes(e->world->house(), c->episodes_per_house, 0, options, &eps));
  if (c->episode_index >= eps.size())
    return Status(StatusCode::kInvalidArgument, "house " + std::to_string(seed) + " has only " +
                                                    std::to_string(eps.size()) + " episodes");
  e->episode = eps[c->episode_index];
  e->detector_rng.seed(sim::EpisodeSeed(c->seed, e->episode.episode_id));
  e->state = sim::AgentState{e->episode.start_position, e->episode.start_yaw};
  Record(e.get(), sim::Action::kStop, false);
  *out = e.release();
  return Status::Ok();
}

Status Render(intentnav_sim_episode* e, intentnav_sim_frame* f) {
  const auto& cam = e->camera;
  const std::size_t pixels = static_cast<std::size_t>(cam.width) * cam.height;
  if (f->depth != nullptr && f->depth_size < pixels * sizeof(float))
    return Status(StatusCode::kBufferTooSmall, "depth_size " + std::to_string(f->depth_size) +
                                                   " is below " + std::to_string(pixels * 4));
  if (f->rgb != nullptr && f->rgb_size < pixels * 3)
    return Status(StatusCode::kBufferTooSmall, "rgb_size " + std::to_string(f->rgb_size) +
                                                   " is below " + std::to_string(pixels * 3));
  const sim::AgentState& s = e->state;
  const intentnav::Pose3 camera = intentnav::OpticalFrameOf(
      intentnav::PoseFromXyzRpy(s.position.x(), s.position.y(), cam.mount_height, 0, 0, s.yaw));
  e->world->renderer()->Render(camera, e->k, cam.width, cam.height, cam.clip, &e->frame);
  e->detections = sim::SimulateDetections(e->frame, sim::HouseObjectCategories(), e->time,
                                          e->detector, &e->detector_rng);
  e->rendered = true;
  if (f->depth != nullptr) std::memcpy(f->depth, e->frame.depth.data(), pixels * sizeof(float));
  if (f->rgb != nullptr) std::memcpy(f->rgb, e->frame.rgb.data(), pixels * 3);
  const Eigen::Quaterniond q(camera.linear());
  for (int i = 0; i < 3; ++i) f->camera_position[i] = camera.translation()[i];
  f->camera_orientation[0] = q.w();
  f->camera_orientation[1] = q.x();
  f->camera_orientation[2] = q.y();
  f->camera_orientation[3] = q.z();
  f->stamp = e->time;
  f->detection_count = e->detections.size();
  return Status::Ok();
}

Status Detections(intentnav_sim_episode* e, intentnav_detection* out, size_t capacity,
                  size_t* count) {
  if (count == nullptr) return Status(StatusCode::kNullArgument, "count is NULL");
  if (!e->rendered) return Status(StatusCode::kNotReady, "no frame rendered yet");
  *count = e->detections.size();
  if (capacity < e->detections.size())
    return Status(
        StatusCode::kBufferTooSmall,
        std::to_string(e->detections.size()) + " detections, capacity " + std::to_string(capacity));
  if (e->detections.empty()) return Status::Ok();
  if (out == nullptr) return Status(StatusCode::kNullArgument, "detections is NULL");
  const std::size_t stride = out[0].struct_size != 0 ? out[0].struct_size : sizeof *out;
  if (stride < sizeof *out)
    return Status(StatusCode::kStructSize, "detections[0].struct_size is below this header's");
  for (std::size_t i = 0; i < e->detections.size(); ++i) {
    const sim::Detection& d = e->detections[i];
    intentnav_detection c;
    std::memset(&c, 0, sizeof c);
    c.struct_size = static_cast<uint32_t>(stride);
    c.label = d.label.c_str();
    c.confidence = d.confidence;
    c.x0 = d.x0;
    c.y0 = d.y0;
    c.x1 = d.x1;
    c.y1 = d.y1;
    c.mask = d.mask.empty() ? nullptr : d.mask.data();
    c.mask_size = d.mask.size();
    std::memcpy(reinterpret_cast<char*>(out) + i * stride, &c, sizeof c);
  }
  return Status::Ok();
}

Status Metrics(const intentnav_sim_episode& e, intentnav_sim_metrics* m) {
  sim::EpisodeMetrics r;
  INTENTNAV_RETURN_IF_ERROR(
      sim::ScoreClosedLoopEpisode(e.world->grid(), e.episode, e.trajectory, nullptr, &r));
  m->called_stop = r.called_stop ? 1 : 0;
  m->success = r.success ? 1 : 0;
  m->spl = r.spl;
  m->soft_spl = r.soft_spl;
  m->dtg = r.dtg;
  m->geodesic_start = r.geodesic_start;
  m->path_length = r.path_length;
  m->final_view_point_distance = r.final_view_point_distance;
  m->actions = static_cast<int32_t>(e.trajectory.steps.size()) - 1;
  m->collisions = e.collisions;
  return Status::Ok();
}

// Copies a NUL-terminated string into a fixed field (cut to fit).
template <std::size_t N>
void CopyString(const std::string& s, char (&dst)[N]) {
  const std::size_t n = std::min(s.size(), N - 1);
  std::memcpy(dst, s.data(), n);
  dst[n] = '\0';
}

// Writes at most struct_size bytes of `full` to `out` (an older caller's shorter struct).
template <typename T>
void CopyOut(T* out, const T& full) {
  const uint32_t size = out->struct_size;
  std::memcpy(out, &full, std::min<std::size_t>(size, sizeof full));
  out->struct_size = size;
}

}  // namespace

extern "C" {

void intentnav_sim_episode_config_init(intentnav_sim_episode_config* c) {
  if (c == nullptr) return;
  std::memset(c, 0, sizeof *c);
  c->struct_size = sizeof *c;
  c->split = "val";
  c->episodes_per_house = 5;
  const sim::SimCamera cam;
  c->width = cam.width;
  c->height = cam.height;
  c->hfov = cam.hfov;
  c->camera_height = cam.mount_height;
  c->motion_profile = INTENTNAV_SIM_WHEELED;
}

intentnav_status intentnav_sim_episode_create(const intentnav_sim_episode_config* config,
                                              uint32_t api_version, intentnav_sim_episode** out) {
  return simcapi::Guarded([&] { return Create(config, api_version, out); });
}

void intentnav_sim_episode_destroy(intentnav_sim_episode* episode) {
  try {
    delete episode;
  } catch (...) {
    // Destructors do not throw; the firewall stays anyway.
  }
}

intentnav_status intentnav_sim_episode_get_info(const intentnav_sim_episode* e,
                                                intentnav_sim_episode_info* info) {
  return simcapi::Guarded([&] {
    if (e == nullptr || info == nullptr)
      return Status(StatusCode::kNullArgument, "episode or info is NULL");
    INTENTNAV_RETURN_IF_ERROR(simcapi::CheckStructSize(
        info, offsetof(intentnav_sim_episode_info, step_seconds) + sizeof(double),
        "intentnav_sim_episode_info"));
    intentnav_sim_episode_info r;
    std::memset(&r, 0, sizeof r);
    r.struct_size = sizeof r;
    CopyString(e->episode.episode_id, r.episode_id);
    CopyString(e->episode.object_category, r.goal);
    r.house_seed = e->episode.house_seed;
    r.start_x = e->episode.start_position.x();
    r.start_y = e->episode.start_position.y();
    r.start_yaw = e->episode.start_yaw;
    r.geodesic_distance = e->episode.geodesic_distance;
    r.max_actions = e->episode.max_actions;
    r.width = e->camera.width;
    r.height = e->camera.height;
    r.fx = e->k.fx;
    r.fy = e->k.fy;
    r.cx = e->k.cx;
    r.cy = e->k.cy;
    r.camera_height = e->camera.mount_height;
    r.forward_step = e->actions.forward_step;
    r.turn_angle = e->actions.turn_angle;
    r.step_seconds = e->step_seconds;
    CopyOut(info, r);
    return Status::Ok();
  });
}

intentnav_status intentnav_sim_episode_get_state(const intentnav_sim_episode* e,
                                                 intentnav_sim_state* state) {
  return simcapi::Guarded([&] {
    if (e == nullptr || state == nullptr)
      return Status(StatusCode::kNullArgument, "episode or state is NULL");
    INTENTNAV_RETURN_IF_ERROR(simcapi::CheckStructSize(
        state, offsetof(intentnav_sim_state, done) + sizeof(int32_t), "intentnav_sim_state"));
    intentnav_sim_state r;
    std::memset(&r, 0, sizeof r);
    r.struct_size = sizeof r;
    r.x = e->state.position.x();
    r.y = e->state.position.y();
    r.yaw = e->state.yaw;
    r.time = e->time;
    r.actions = static_cast<int32_t>(e->trajectory.steps.size()) - 1;
    r.collisions = e->collisions;
    r.collided = e->collided ? 1 : 0;
    r.done = Done(*e) ? 1 : 0;
    CopyOut(state, r);
    return Status::Ok();
  });
}

intentnav_status intentnav_sim_episode_step(intentnav_sim_episode* e, int32_t action) {
  return simcapi::Guarded([&] {
    if (e == nullptr) return Status(StatusCode::kNullArgument, "episode is NULL");
    if (Done(*e)) return Status(StatusCode::kNotReady, "the episode is over");
    if (action < INTENTNAV_ACTION_STOP || action > INTENTNAV_ACTION_TURN_RIGHT)
      return Status(StatusCode::kInvalidArgument,
                    "action " + std::to_string(action) + " is not STOP .. TURN_RIGHT (0..3)");
    const sim::Agent agent(&e->world->grid(), e->actions);
    bool collided = false;
    INTENTNAV_RETURN_IF_ERROR(agent.Step(static_cast<sim::Action>(action), &e->state, &collided));
    e->time += e->step_seconds;
    e->stopped = action == INTENTNAV_ACTION_STOP;
    Record(e, static_cast<sim::Action>(action), collided);
    return Status::Ok();
  });
}

intentnav_status intentnav_sim_episode_step_velocity(intentnav_sim_episode* e, double vx, double vy,
                                                     double wz, double duration) {
  return simcapi::Guarded([&] {
    if (e == nullptr) return Status(StatusCode::kNullArgument, "episode is NULL");
    if (Done(*e)) return Status(StatusCode::kNotReady, "the episode is over");
    if (!std::isfinite(duration)) return Status(StatusCode::kNonFinite, "duration is not finite");
    if (!(duration > 0.0 && duration <= 10.0))
      return Status(StatusCode::kInvalidArgument, "duration must be in (0, 10] s");
    const sim::Agent agent(&e->world->grid(), e->actions);
    bool collided = false;
    INTENTNAV_RETURN_IF_ERROR(
        agent.StepVelocity(e->profile, vx, vy, wz, duration, &e->state, &collided));
    e->time += duration;
    Record(e, sim::Action::kOther, collided);
    return Status::Ok();
  });
}

intentnav_status intentnav_sim_episode_render(intentnav_sim_episode* e, intentnav_sim_frame* f) {
  return simcapi::Guarded([&] {
    if (e == nullptr || f == nullptr)
      return Status(StatusCode::kNullArgument, "episode or frame is NULL");
    INTENTNAV_RETURN_IF_ERROR(simcapi::CheckStructSize(
        f, offsetof(intentnav_sim_frame, detection_count) + sizeof(size_t), "intentnav_sim_frame"));
    return Render(e, f);
  });
}

intentnav_status intentnav_sim_episode_get_detections(intentnav_sim_episode* e,
                                                      intentnav_detection* detections,
                                                      size_t capacity, size_t* count) {
  return simcapi::Guarded([&] {
    if (e == nullptr) return Status(StatusCode::kNullArgument, "episode is NULL");
    return Detections(e, detections, capacity, count);
  });
}

intentnav_status intentnav_sim_episode_get_metrics(const intentnav_sim_episode* e,
                                                   intentnav_sim_metrics* metrics) {
  return simcapi::Guarded([&] {
    if (e == nullptr || metrics == nullptr)
      return Status(StatusCode::kNullArgument, "episode or metrics is NULL");
    INTENTNAV_RETURN_IF_ERROR(simcapi::CheckStructSize(
        metrics, offsetof(intentnav_sim_metrics, collisions) + sizeof(int32_t),
        "intentnav_sim_metrics"));
    intentnav_sim_metrics r;
    std::memset(&r, 0, sizeof r);
    r.struct_size = sizeof r;
    INTENTNAV_RETURN_IF_ERROR(Metrics(*e, &r));
    CopyOut(metrics, r);
    return Status::Ok();
  });
}

}  // extern "C"
