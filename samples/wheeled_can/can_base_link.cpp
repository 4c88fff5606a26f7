#include "can_base_link.h"

#include <algorithm>
#include <cmath>

#include "intentnav/can/loopback_transport.h"
#include "intentnav/can/slcan_transport.h"
#include "intentnav/sim/can/pty_pair.h"
#include "intentnav/sim/can/simulated_can_base.h"

namespace intentnav::samples {

struct CanBaseLink::Impl {
  CanBaseLinkOptions options;
  runtime::Navigator* navigator = nullptr;
  std::unique_ptr<can::LoopbackBus> bus;
  std::unique_ptr<can::FrameTransport> host, robot;
  std::unique_ptr<can::BaseDriver> driver;
  std::unique_ptr<can::BaseController> controller;
  std::unique_ptr<can::SimulatedCanBase> robot_base;
  double drift = 0.0;
  sim::AgentState start;
  double robot_clock = 0.0;
};

CanBaseLink::CanBaseLink(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CanBaseLink::~CanBaseLink() = default;

Status CanBaseLink::Create(runtime::Navigator* navigator, const CanBaseLinkOptions& options,
                           std::unique_ptr<CanBaseLink>* out) {
  if (navigator == nullptr || out == nullptr)
    return Status(StatusCode::kNullArgument, "can link: navigator or out is null");
  if (options.transport != "loopback" && options.transport != "slcan-pty")
    return Status(StatusCode::kInvalidArgument, "can link: unknown sim transport '" +
                                                    options.transport + "' (loopback, slcan-pty)");
  INTENTNAV_RETURN_IF_ERROR(can::BaseController::ValidateOptions(options.base.controller));
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->navigator = navigator;
  out->reset(new CanBaseLink(std::move(impl)));
  return Status::Ok();
}

// Every episode gets a powered-up base at the start pose, a fresh bus and a fresh host
// stack (driver odometry, controller watchdog and follower all start from zero).
Status CanBaseLink::Begin(const sim::AgentState& start, double now) {
  Impl& m = *impl_;
  m.controller.reset();
  m.driver.reset();
  m.robot_base.reset();
  m.host.reset();
  m.robot.reset();
  m.bus.reset();
  if (m.options.transport == "loopback") {
    m.bus = std::make_unique<can::LoopbackBus>();
    m.host = m.bus->Connect();
    m.robot = m.bus->Connect();
  } else {
    int master = -1, slave = -1;
    INTENTNAV_RETURN_IF_ERROR(can::OpenPtyPair(&master, &slave));
    m.host = std::make_unique<can::SlcanTransport>(slave, can::SlcanOptions{});
    m.robot = std::make_unique<can::SlcanTransport>(master, can::SlcanOptions{});
  }
  INTENTNAV_RETURN_IF_ERROR(can::CreateBaseDriver(m.options.base, m.host.get(), &m.driver));
  INTENTNAV_RETURN_IF_ERROR(
      can::SimulatedCanBase::Create(m.options.base, m.robot.get(), &m.robot_base));
  INTENTNAV_RETURN_IF_ERROR(
      can::BaseController::Create(m.driver.get(), m.options.base.controller, &m.controller));
  INTENTNAV_RETURN_IF_ERROR(m.controller->FollowNavigator(m.navigator));
  m.start = start;
  m.robot_clock = now;
  m.drift = 0.0;
  return m.driver->Enable(now);
}

Status CanBaseLink::Control(const runtime::UpdateResult& update, bool fresh,
                            const sim::AgentState& believed, double now) {
  Impl& m = *impl_;
  if (fresh) INTENTNAV_RETURN_IF_ERROR(m.controller->SetUpdate(update, now));
  // Between frames the controller steers on the newest odometry, like a real base would.
  sim::AgentState pose = believed;
  if (!PoseEstimate(&pose)) {
    sim::AgentState odometry;
    if (OdometryPose(&odometry))
      m.drift = std::max(m.drift, (odometry.position - believed.position).norm());
  }
  INTENTNAV_RETURN_IF_ERROR(m.controller->SetPose(pose.position, pose.yaw, now));
  const Status tick = m.controller->Tick(now);
  if (!tick.ok() && tick.code() != StatusCode::kNotReady) return tick;
  const runtime::WaypointFollower* f = m.controller->follower();
  if (f != nullptr && f->wants_new_decision())
    INTENTNAV_RETURN_IF_ERROR(m.navigator->RequestDecision(true));
  return Status::Ok();
}

Status CanBaseLink::Advance(double now, double dt, sim::BodyVelocity* executed) {
  Impl& m = *impl_;
  m.robot_clock = now + dt;
  INTENTNAV_RETURN_IF_ERROR(m.robot_base->Step(m.robot_clock, dt));
  const can::BodyTwist v = m.robot_base->velocity();
  *executed = sim::BodyVelocity{v.vx, v.vy, v.wz};
  return Status::Ok();
}

// The driver's wheel odometry (the base's own frame, zero at power-up) anchored at the start.
bool CanBaseLink::OdometryPose(sim::AgentState* pose) const {
  if (!impl_->driver) return false;
  const can::DriverStatus s = impl_->driver->status();
  if (!s.feedback.valid) return false;
  const sim::AgentState& a = impl_->start;
  const can::Pose2& o = s.feedback.odometry;
  const double c = std::cos(a.yaw), sn = std::sin(a.yaw);
  pose->position = a.position + Eigen::Vector2d(c * o.x - sn * o.y, sn * o.x + c * o.y);
  pose->yaw = std::remainder(a.yaw + o.yaw, 2.0 * M_PI);
  return true;
}

// The skid-steer AgileX localises on its wheel odometry (the simulated chassis stalls its
// wheels at obstacles, so the odometry stays honest). Mecanum rollers slip sideways against
// obstacles, so that robot localises like the paper's mecanum robot did, on an external
// state estimate (here the truth); its wheel odometry is only compared against it.
bool CanBaseLink::PoseEstimate(sim::AgentState* pose) const {
  return impl_->options.base.protocol == "agilex" && OdometryPose(pose);
}

void CanBaseLink::Blocked() {
  if (impl_->robot_base) impl_->robot_base->SetStalled();
}

double CanBaseLink::odometry_drift() const { return impl_->drift; }

can::BaseControllerStatus CanBaseLink::controller_status() const {
  return impl_->controller ? impl_->controller->status() : can::BaseControllerStatus{};
}
can::BusHealth CanBaseLink::host_bus() const {
  return impl_->host ? impl_->host->Health() : can::BusHealth{};
}

}  // namespace intentnav::samples
