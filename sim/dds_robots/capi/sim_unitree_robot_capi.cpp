// The simulated Unitree robot of the C API: SimulatedUnitreeRobot (the Go2 sport / G1 loco
// request server) on its own participant, with the episode's agent as its body: each tick
// moves the agent by the twist the robot executed since the previous tick.
#include <algorithm>
#include <cstddef>
#include <memory>
#include <string>

#include "intentnav/dds/participant.h"
#include "intentnav/sim/dds_robots/simulated_unitree_robot.h"
#include "sim_dds_capi_internal.h"

using intentnav::Status;
using intentnav::StatusCode;
namespace dds = intentnav::dds;
namespace dds_capi = intentnav::dds_capi;
using namespace intentnav::sim_dds_capi;

struct intentnav_sim_unitree_robot {
  intentnav_sim_episode* episode = nullptr;
  dds::Participant participant;
  dds::SimulatedUnitreeRobot robot;
  double last_tick = -1.0;
};

namespace {

constexpr std::size_t kConfigV0 =
    offsetof(intentnav_sim_unitree_robot_config, go2_move_hold) + sizeof(double);

Status Create(const intentnav_sim_unitree_robot_config* c, intentnav_sim_episode* episode,
              uint32_t api_version, intentnav_sim_unitree_robot** out) {
  if (c == nullptr || episode == nullptr || out == nullptr)
    return Status(StatusCode::kNullArgument, "config, episode or out is NULL");
  *out = nullptr;
  INTENTNAV_RETURN_IF_ERROR(dds_capi::CheckVersion(api_version));
  INTENTNAV_RETURN_IF_ERROR(
      dds_capi::CheckStructSize(c, kConfigV0, "intentnav_sim_unitree_robot_config"));
  if (c->robot != INTENTNAV_UNITREE_GO2 && c->robot != INTENTNAV_UNITREE_G1)
    return Status(StatusCode::kInvalidArgument, "config.robot is not GO2 (0) or G1 (1)");
  if (!std::isfinite(c->go2_move_hold))
    return Status(StatusCode::kNonFinite, "config.go2_move_hold is not finite");
  if (c->go2_move_hold <= 0.0)
    return Status(StatusCode::kInvalidArgument, "config.go2_move_hold must be > 0");
  dds::DomainOptions domain;
  INTENTNAV_RETURN_IF_ERROR(dds_capi::FromDomain(c->domain, &domain));
  dds::SimulatedUnitreeRobotOptions o;
  o.flavor = c->robot == INTENTNAV_UNITREE_G1 ? dds::UnitreeFlavor::kG1 : dds::UnitreeFlavor::kGo2;
  o.service = c->service != nullptr ? c->service : "sport";
  o.go2_move_hold_s = c->go2_move_hold;
  auto r = std::make_unique<intentnav_sim_unitree_robot>();
  r->episode = episode;
  INTENTNAV_RETURN_IF_ERROR(r->participant.Open(domain));
  if (Status s = r->robot.Open(r->participant, o); !s.ok()) {
    if (s.code() == StatusCode::kInvalidArgument)
      return Status(StatusCode::kInvalidArgument, "config: " + s.message());
    return s;
  }
  *out = r.release();
  return Status::Ok();
}

Status Tick(intentnav_sim_unitree_robot* r, double now) {
  INTENTNAV_RETURN_IF_ERROR(dds_capi::CheckNow(now, r->last_tick));
  intentnav_sim_state s{};
  s.struct_size = sizeof s;
  INTENTNAV_RETURN_IF_ERROR(FromSim(intentnav_sim_episode_get_state(r->episode, &s), "episode"));
  if (s.done) return Status(StatusCode::kNotReady, "the episode is done");
  if (r->last_tick >= 0.0 && now - r->last_tick > 10.0)
    return Status(StatusCode::kInvalidArgument, "more than 10 s since the last tick");
  if (r->last_tick >= 0.0) {
    // The twist commanded before this tick, for as long as it held (a Go2 Move expires).
    const dds::SimulatedRobotState rs = r->robot.state();
    const double held = std::min(now, rs.command_expires) - r->last_tick;
    const bool moving = rs.cmd_vx != 0.0 || rs.cmd_vy != 0.0 || rs.cmd_wz != 0.0;
    if (held > 0.0 && moving) {
      INTENTNAV_RETURN_IF_ERROR(FromSim(
          intentnav_sim_episode_step_velocity(r->episode, rs.cmd_vx, rs.cmd_vy, rs.cmd_wz, held),
          "step_velocity"));
    }
  }
  INTENTNAV_RETURN_IF_ERROR(r->robot.Poll(now));
  r->last_tick = now;
  return Status::Ok();
}

}  // namespace

void intentnav_sim_unitree_robot_config_init(intentnav_sim_unitree_robot_config* c) {
  if (c == nullptr) return;
  *c = intentnav_sim_unitree_robot_config{};
  c->struct_size = sizeof *c;
  dds_capi::InitDomain(&c->domain);
  c->robot = INTENTNAV_UNITREE_GO2;
  c->service = "sport";
  c->go2_move_hold = dds::SimulatedUnitreeRobotOptions{}.go2_move_hold_s;
}

intentnav_status intentnav_sim_unitree_robot_create(
    const intentnav_sim_unitree_robot_config* config, intentnav_sim_episode* episode,
    uint32_t api_version, intentnav_sim_unitree_robot** out) {
  return Guarded([&] { return Create(config, episode, api_version, out); });
}

void intentnav_sim_unitree_robot_destroy(intentnav_sim_unitree_robot* robot) {
  try {
    delete robot;
  } catch (...) {
  }
}

intentnav_status intentnav_sim_unitree_robot_wait_for_requests(intentnav_sim_unitree_robot* r,
                                                               uint64_t count, double timeout_s) {
  return Guarded([&] {
    if (r == nullptr) return Status(StatusCode::kNullArgument, "robot is NULL");
    if (r->last_tick < 0.0) return Status(StatusCode::kNotReady, "no tick yet");
    return WaitBounded(timeout_s, "the requests", [&](bool* ok) {
      // Taken at the latest tick's time: they act from then on.
      INTENTNAV_RETURN_IF_ERROR(r->robot.Poll(r->last_tick));
      *ok = r->robot.state().requests >= count;
      return Status::Ok();
    });
  });
}

intentnav_status intentnav_sim_unitree_robot_tick(intentnav_sim_unitree_robot* r, double now) {
  return Guarded([&] {
    if (r == nullptr) return Status(StatusCode::kNullArgument, "robot is NULL");
    return Tick(r, now);
  });
}

intentnav_status intentnav_sim_unitree_robot_get_status(const intentnav_sim_unitree_robot* r,
                                                        intentnav_sim_unitree_robot_status* out) {
  return Guarded([&] {
    if (r == nullptr || out == nullptr)
      return Status(StatusCode::kNullArgument, "robot or status is NULL");
    INTENTNAV_RETURN_IF_ERROR(dds_capi::CheckStructSize(
        out, offsetof(intentnav_sim_unitree_robot_status, fsm_id) + sizeof(int32_t),
        "intentnav_sim_unitree_robot_status"));
    const dds::SimulatedRobotState rs = r->robot.state();
    intentnav_sim_unitree_robot_status s{};
    s.requests = rs.requests;
    s.move_requests = rs.move_requests;
    s.stop_requests = rs.stop_requests;
    s.malformed_requests = rs.malformed_requests;
    s.unknown_api_requests = rs.unknown_api_requests;
    s.replies_sent = rs.replies_sent;
    s.vx = rs.vx;
    s.vy = rs.vy;
    s.wz = rs.wz;
    s.last_stop_time = rs.last_stop_time;
    dds_capi::CopyText(s.mode, sizeof s.mode, rs.mode);
    s.fsm_id = rs.fsm_id;
    dds_capi::CopyOut(out, s);
    return Status::Ok();
  });
}
