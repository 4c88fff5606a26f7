#include "can_base_link.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>

#include "intentnav/can/agilex_base_driver.h"
#include "intentnav/can/loopback_transport.h"
#include "intentnav/can/simulated_agilex_base.h"
#include "intentnav/can/slcan_transport.h"

namespace intentnav::samples {
namespace {

// A pseudo-terminal pair in raw mode: the host's slcan transport on the slave (what a
// USB-CAN adapter's /dev/ttyACM0 would be), the simulated base's on the master.
Status OpenRawPty(int* master, int* slave) {
  const int m = posix_openpt(O_RDWR | O_NOCTTY);
  if (m < 0 || grantpt(m) != 0 || unlockpt(m) != 0 || ptsname(m) == nullptr) {
    if (m >= 0) ::close(m);
    return Status(StatusCode::kIo, "cannot open a pseudo-terminal pair");
  }
  const int s = ::open(ptsname(m), O_RDWR | O_NOCTTY);
  if (s < 0) {
    ::close(m);
    return Status(StatusCode::kIo, "cannot open the pseudo-terminal slave");
  }
  for (int fd : {m, s}) {
    termios tio{};
    if (tcgetattr(fd, &tio) == 0) {
      cfmakeraw(&tio);
      tcsetattr(fd, TCSANOW, &tio);
    }
  }
  *master = m;
  *slave = s;
  return Status::Ok();
}

}  // namespace

struct CanBaseLink::Impl {
  CanBaseLinkOptions options;
  runtime::Navigator* navigator = nullptr;
  std::unique_ptr<can::LoopbackBus> bus;
  std::unique_ptr<can::FrameTransport> host, robot;
  std::unique_ptr<can::BaseDriver> driver;
  std::unique_ptr<can::BaseController> controller;
  std::unique_ptr<can::SimulatedAgilexBase> agilex;
  sim::AgentState start;
  double robot_clock = 0.0;
};

CanBaseLink::CanBaseLink(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CanBaseLink::~CanBaseLink() = default;

Status CanBaseLink::Create(runtime::Navigator* navigator, const CanBaseLinkOptions& options,
                           std::unique_ptr<CanBaseLink>* out) {
  if (navigator == nullptr || out == nullptr)
    return Status(StatusCode::kNullArgument, "can link: navigator or out is null");
  if (options.protocol != "agilex")
    return Status(StatusCode::kInvalidArgument,
                  "can link: unknown protocol '" + options.protocol + "' (agilex, cia402)");
  if (options.transport != "loopback" && options.transport != "slcan-pty")
    return Status(StatusCode::kInvalidArgument, "can link: unknown sim transport '" +
                                                    options.transport + "' (loopback, slcan-pty)");
  INTENTNAV_RETURN_IF_ERROR(can::BaseController::ValidateOptions(options.controller));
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
  m.agilex.reset();
  m.host.reset();
  m.robot.reset();
  m.bus.reset();
  if (m.options.transport == "loopback") {
    m.bus = std::make_unique<can::LoopbackBus>();
    m.host = m.bus->Connect();
    m.robot = m.bus->Connect();
  } else {
    int master = -1, slave = -1;
    INTENTNAV_RETURN_IF_ERROR(OpenRawPty(&master, &slave));
    m.host = std::make_unique<can::SlcanTransport>(slave, can::SlcanOptions{});
    m.robot = std::make_unique<can::SlcanTransport>(master, can::SlcanOptions{});
  }
  can::AgilexDriverOptions d;
  can::SimulatedAgilexOptions b;
  d.odometry_track_width = b.track_width;  // the simulated Scout's track
  m.driver = std::make_unique<can::AgilexBaseDriver>(m.host.get(), d);
  m.agilex = std::make_unique<can::SimulatedAgilexBase>(m.robot.get(), b);
  INTENTNAV_RETURN_IF_ERROR(
      can::BaseController::Create(m.driver.get(), m.options.controller, &m.controller));
  INTENTNAV_RETURN_IF_ERROR(m.controller->FollowNavigator(m.navigator));
  m.start = start;
  m.robot_clock = now;
  return m.driver->Enable(now);
}

Status CanBaseLink::Control(const runtime::UpdateResult& update, bool fresh,
                            const sim::AgentState& believed, double now) {
  Impl& m = *impl_;
  if (fresh) INTENTNAV_RETURN_IF_ERROR(m.controller->SetUpdate(update, now));
  // Between frames the controller steers on the newest odometry, like a real base would.
  sim::AgentState pose = believed;
  (void)PoseEstimate(&pose);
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
  INTENTNAV_RETURN_IF_ERROR(m.agilex->Step(m.robot_clock, dt));
  const can::BodyTwist& v = m.agilex->velocity();
  *executed = sim::BodyVelocity{v.vx, v.vy, v.wz};
  return Status::Ok();
}

bool CanBaseLink::PoseEstimate(sim::AgentState* pose) const {
  const can::DriverStatus s = impl_->driver->status();
  if (!s.feedback.valid) return false;
  const sim::AgentState& a = impl_->start;
  const can::Pose2& o = s.feedback.odometry;
  const double c = std::cos(a.yaw), sn = std::sin(a.yaw);
  pose->position = a.position + Eigen::Vector2d(c * o.x - sn * o.y, sn * o.x + c * o.y);
  pose->yaw = std::remainder(a.yaw + o.yaw, 2.0 * M_PI);
  return true;
}

void CanBaseLink::Blocked() { impl_->agilex->SetStalled(); }

can::BaseControllerStatus CanBaseLink::controller_status() const {
  return impl_->controller ? impl_->controller->status() : can::BaseControllerStatus{};
}
can::BusHealth CanBaseLink::host_bus() const {
  return impl_->host ? impl_->host->Health() : can::BusHealth{};
}

}  // namespace intentnav::samples
