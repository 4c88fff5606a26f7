#include "unitree_link.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "intentnav/dds/g1_loco_client.h"
#include "intentnav/dds/go2_sport_client.h"
#include "intentnav/dds/participant.h"

namespace intentnav::samples {

Status OpenVelocityClient(const dds::Participant& participant, dds::UnitreeFlavor flavor,
                          const std::string& service, double match_timeout_s,
                          std::unique_ptr<dds::VelocityClient>* out) {
  dds::RequestClientOptions ro;
  ro.service = service;
  dds::RequestClient* rc = nullptr;
  if (flavor == dds::UnitreeFlavor::kGo2) {
    auto c = std::make_unique<dds::Go2SportClient>();
    INTENTNAV_RETURN_IF_ERROR(c->Open(participant, ro));
    rc = &c->client();
    *out = std::move(c);
  } else {
    dds::G1LocoClientOptions go;
    go.request = ro;
    auto c = std::make_unique<dds::G1LocoClient>();
    INTENTNAV_RETURN_IF_ERROR(c->Open(participant, go));
    rc = &c->client();
    *out = std::move(c);
  }
  return rc->WaitForMatchedReader(match_timeout_s);
}

struct UnitreeLink::Impl {
  UnitreeLinkOptions options;
  runtime::Navigator* navigator = nullptr;
  dds::Participant host_participant, robot_participant;
  dds::SimulatedUnitreeRobot robot;
  dds::MotionStreamer streamer;
  std::unique_ptr<runtime::WaypointFollower> follower;
  // The DDS clocks (streamer, robot) never go back: each episode starts `base` later.
  double base = 0.0, last = 0.0;
  sim::AgentState start;
  double anchor_x = 0.0, anchor_y = 0.0, anchor_yaw = 0.0;  // robot odometry at Begin
  uint64_t sent_total = 0;  // requests the streamer put out since Create
  dds::MotionStreamerStats streamer0;
  dds::SimulatedRobotState robot0;
  UnitreeLinkStats episode;

  uint64_t SentNow() const { return streamer.stats().velocity_sent + streamer.stats().stops_sent; }
  // Polls the robot at t until it took every request sent so far, for at most the bound.
  Status Deliver(double t) {
    const auto w0 = std::chrono::steady_clock::now();
    for (;;) {
      INTENTNAV_RETURN_IF_ERROR(robot.Poll(t));
      if (robot.state().requests >= SentNow()) break;
      const double waited =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      if (waited >= options.delivery_wait_s) {
        ++episode.late_deliveries;
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
    const double ms =
        1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    episode.max_delivery_wait_ms = std::max(episode.max_delivery_wait_ms, ms);
    return Status::Ok();
  }
};

UnitreeLink::UnitreeLink(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
UnitreeLink::~UnitreeLink() {
  if (impl_ && impl_->robot_participant.is_open()) {
    (void)impl_->streamer.Stop(impl_->last);
  }
}

Status UnitreeLink::Create(runtime::Navigator* navigator, const UnitreeLinkOptions& options,
                           std::unique_ptr<UnitreeLink>* out) {
  if (navigator == nullptr || out == nullptr)
    return Status(StatusCode::kNullArgument, "unitree link: navigator or out is null");
  auto m = std::make_unique<Impl>();
  m->options = options;
  m->navigator = navigator;
  INTENTNAV_RETURN_IF_ERROR(m->robot_participant.Open(options.domain));
  INTENTNAV_RETURN_IF_ERROR(m->host_participant.Open(options.domain));
  dds::SimulatedUnitreeRobotOptions ro;
  ro.flavor = options.flavor;
  ro.service = options.service;
  INTENTNAV_RETURN_IF_ERROR(m->robot.Open(m->robot_participant, ro));
  std::unique_ptr<dds::VelocityClient> client;
  INTENTNAV_RETURN_IF_ERROR(OpenVelocityClient(m->host_participant, options.flavor, options.service,
                                               options.match_timeout_s, &client));
  INTENTNAV_RETURN_IF_ERROR(m->streamer.Init(std::move(client), options.streamer));
  m->follower = std::make_unique<runtime::WaypointFollower>(navigator, options.follower);
  out->reset(new UnitreeLink(std::move(m)));
  return Status::Ok();
}

Status UnitreeLink::Begin(const sim::AgentState& start, double now) {
  Impl& m = *impl_;
  m.base = m.last + 1.0 - now;
  const double t = m.base + now;
  m.follower = std::make_unique<runtime::WaypointFollower>(m.navigator, m.options.follower);
  // The robot stands still at the start: one stop, delivered before the episode runs.
  INTENTNAV_RETURN_IF_ERROR(m.streamer.Stop(t));
  m.last = t;
  m.episode = UnitreeLinkStats{};
  INTENTNAV_RETURN_IF_ERROR(m.Deliver(t));
  m.streamer0 = m.streamer.stats();
  m.robot0 = m.robot.state();
  m.episode = UnitreeLinkStats{};
  m.start = start;
  m.anchor_x = m.robot0.x;
  m.anchor_y = m.robot0.y;
  m.anchor_yaw = m.robot0.yaw;
  return Status::Ok();
}

Status UnitreeLink::Control(const runtime::UpdateResult& update, bool, const sim::AgentState& b,
                            double now) {
  Impl& m = *impl_;
  const double t = m.base + now;
  m.last = t;
  sim::AgentState pose = b;
  (void)PoseEstimate(&pose);
  planning::VelocityCommand c;
  INTENTNAV_RETURN_IF_ERROR(m.follower->NextVelocity(update, pose.position, pose.yaw, &c));
  if (update.state == runtime::NavState::kStop || update.state == runtime::NavState::kExhausted) {
    c = planning::VelocityCommand{};
  }
  INTENTNAV_RETURN_IF_ERROR(m.streamer.SetTarget(c.vx, c.vy, c.wz, t));
  const Status tick = m.streamer.Tick(t);
  if (!tick.ok()) return tick;
  if (m.follower->wants_new_decision())
    INTENTNAV_RETURN_IF_ERROR(m.navigator->RequestDecision(true));
  // The episode ends at STOP: make sure the stop reached the robot.
  if (update.state == runtime::NavState::kStop || update.state == runtime::NavState::kExhausted)
    INTENTNAV_RETURN_IF_ERROR(m.Deliver(t));
  return Status::Ok();
}

Status UnitreeLink::Advance(double now, double, sim::BodyVelocity* executed) {
  Impl& m = *impl_;
  const double t = m.base + now;
  // DDS delivers asynchronously: wait (bounded) until the robot took this tick's request,
  // so the twist executed over [now, now + dt] is the one commanded at `now`.
  INTENTNAV_RETURN_IF_ERROR(m.Deliver(t));
  const dds::SimulatedRobotState s = m.robot.state();
  *executed = sim::BodyVelocity{s.vx, s.vy, s.wz};
  return Status::Ok();
}

bool UnitreeLink::PoseEstimate(sim::AgentState* pose) const {
  const Impl& m = *impl_;
  if (m.options.pose != PoseSource::kRobotOdometry) return false;
  const dds::SimulatedRobotState s = m.robot.state();
  // The robot's odometry relative to where it stood at Begin, placed at the start pose.
  const double dx = s.x - m.anchor_x, dy = s.y - m.anchor_y;
  const double ca = std::cos(-m.anchor_yaw), sa = std::sin(-m.anchor_yaw);
  const double lx = ca * dx - sa * dy, ly = sa * dx + ca * dy;
  const double c = std::cos(m.start.yaw), sn = std::sin(m.start.yaw);
  pose->position = m.start.position + Eigen::Vector2d(c * lx - sn * ly, sn * lx + c * ly);
  pose->yaw = std::remainder(m.start.yaw + s.yaw - m.anchor_yaw, 2.0 * M_PI);
  return true;
}

void UnitreeLink::Blocked() { ++impl_->episode.blocked_ticks; }

Status UnitreeLink::MeasureWatchdog(double* deadline_s, bool* robot_stopped) {
  Impl& m = *impl_;
  const double period = 0.02;
  double t = m.last + 1.0;
  const uint64_t trips0 = m.streamer.stats().watchdog_stops;
  INTENTNAV_RETURN_IF_ERROR(m.streamer.SetTarget(0.1, 0.0, 0.0, t));
  INTENTNAV_RETURN_IF_ERROR(m.streamer.Tick(t));
  INTENTNAV_RETURN_IF_ERROR(m.Deliver(t));
  const double last_target = t;
  // The controller falls silent: only Tick runs, as a stalled planner's loop would.
  while (m.streamer.stats().watchdog_stops == trips0 && t < last_target + 5.0) {
    t += period;
    INTENTNAV_RETURN_IF_ERROR(m.streamer.Tick(t));
    INTENTNAV_RETURN_IF_ERROR(m.Deliver(t));
  }
  m.last = t;
  const dds::SimulatedRobotState s = m.robot.state();
  *deadline_s = s.last_stop_time - last_target;
  *robot_stopped = s.last_stop_time >= last_target && s.vx == 0.0 && s.vy == 0.0 && s.wz == 0.0;
  return m.streamer.stats().watchdog_stops > trips0
             ? Status::Ok()
             : Status(StatusCode::kTimeout, "the watchdog did not stop the robot within 5 s");
}

UnitreeLinkStats UnitreeLink::stats() const {
  const Impl& m = *impl_;
  UnitreeLinkStats s = m.episode;
  const dds::MotionStreamerStats& st = m.streamer.stats();
  s.velocity_requests = st.velocity_sent - m.streamer0.velocity_sent;
  s.stop_requests = st.stops_sent - m.streamer0.stops_sent;
  s.watchdog_stops = st.watchdog_stops - m.streamer0.watchdog_stops;
  s.send_errors = st.send_errors - m.streamer0.send_errors;
  const dds::SimulatedRobotState r = m.robot.state();
  s.robot_requests = r.requests - m.robot0.requests;
  s.robot_malformed = r.malformed_requests - m.robot0.malformed_requests;
  s.robot_unknown_api = r.unknown_api_requests - m.robot0.unknown_api_requests;
  if (m.follower) {
    s.follower_collisions = m.follower->collisions();
    s.follower_replans = m.follower->replans();
  }
  return s;
}

dds::SimulatedRobotState UnitreeLink::robot_state() const { return impl_->robot.state(); }

}  // namespace intentnav::samples
