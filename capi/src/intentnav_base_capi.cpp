// The C API of the CAN base controller: opens the transport named in the config (SocketCAN,
// slcan, or an in-process bus with a simulated base), builds the protocol driver and the
// BaseController, and converts statuses. Same firewall and error conventions as the
// navigator API; errors of a base are kept on the base handle.
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>

#include "capi_internal.h"
#include "intentnav/can/agilex_base_driver.h"
#include "intentnav/can/base_controller.h"
#include "intentnav/can/loopback_transport.h"
#include "intentnav/can/simulated_agilex_base.h"
#include "intentnav/can/slcan_transport.h"
#include "intentnav/can/socketcan_transport.h"
#include "intentnav/core/log.h"

using intentnav::Status;
using intentnav::StatusCode;
using namespace intentnav::capi;
namespace can = intentnav::can;

static_assert(static_cast<int>(can::DriverState::kEstop) == INTENTNAV_BASE_ESTOP, "pinned");
static_assert(static_cast<int>(can::DriverState::kReady) == INTENTNAV_BASE_READY, "pinned");
static_assert(static_cast<int>(can::SafetyStop::kIdle) == INTENTNAV_BASE_STOP_IDLE, "pinned");
static_assert(static_cast<int>(can::SafetyStop::kFeedbackStale) ==
                  INTENTNAV_BASE_STOP_FEEDBACK_STALE,
              "pinned");
static_assert(static_cast<int>(can::BusState::kBusOff) == 3, "pinned");

struct intentnav_base {
  mutable std::mutex mutex;  // serialises calls on this base
  mutable std::string last_error, returned_error;
  std::unique_ptr<can::LoopbackBus> bus;  // "sim" only
  std::unique_ptr<can::FrameTransport> transport, peer_transport;
  std::unique_ptr<can::BaseDriver> driver;
  std::unique_ptr<can::BaseController> controller;
  std::unique_ptr<can::SimulatedAgilexBase> sim_agilex;
  bool sim_silent = false;
  double sim_clock = -1.0;
  intentnav_navigator* navigator = nullptr;
};

namespace {

intentnav_status RecordBase(const intentnav_base* base, const Status& status) {
  if (status.ok()) return INTENTNAV_OK;
  if (base == nullptr) return Record(nullptr, status);
  const int code = static_cast<int>(status.code());
  if (code < INTENTNAV_ERROR_NULL_ARGUMENT || code > INTENTNAV_ERROR_SELECTOR_FAILED) {
    return RecordBase(base,
                      Status(StatusCode::kInternal,
                             "unmapped status " + std::to_string(code) + ": " + status.message()));
  }
  base->last_error =
      std::string(intentnav::StatusCodeName(status.code())) + ": " + status.message();
  intentnav::Log(intentnav::LogLevel::kDebug, base->last_error);
  return static_cast<intentnav_status>(code);
}

#define INTENTNAV_BASE_RECORD_IF_ERROR(base, expr)                                      \
  do {                                                                                  \
    if (const ::intentnav::Status s_ = (expr); !s_.ok()) return RecordBase((base), s_); \
  } while (0)

#define INTENTNAV_REQUIRE_BASE(b) \
  if ((b) == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "base is NULL")

#define INTENTNAV_BASE_END(base)                                                                   \
  }                                                                                                \
  catch (const std::bad_alloc&) {                                                                  \
    return RecordBase(base, Status(StatusCode::kOutOfMemory, "out of memory"));                    \
  }                                                                                                \
  catch (const std::exception& e) {                                                                \
    return RecordBase(base, Status(StatusCode::kInternal, std::string("exception: ") + e.what())); \
  }                                                                                                \
  catch (...) {                                                                                    \
    return RecordBase(base, Status(StatusCode::kInternal, "unknown exception"));                   \
  }

Status ToOptions(const intentnav_base_config& c, can::BaseControllerOptions* o) {
  o->limits = {c.max_vx, c.max_vy, c.max_wz, c.max_ax, c.max_ay, c.max_aw};
  o->command_rate = c.command_rate;
  o->command_timeout = c.command_timeout;
  o->pose_timeout = c.pose_timeout;
  o->feedback_timeout = c.feedback_timeout;
  return can::BaseController::ValidateOptions(*o);
}

Status OpenTransport(const intentnav_base_config& c, intentnav_base* b) {
  if (c.transport == nullptr) return Status(StatusCode::kNullArgument, "config.transport is NULL");
  const std::string t = c.transport;
  if (t == "sim") {
    b->bus = std::make_unique<can::LoopbackBus>();
    b->transport = b->bus->Connect();
    b->peer_transport = b->bus->Connect();
    return Status::Ok();
  }
  if (t.rfind("socketcan:", 0) == 0 && t.size() > 10) {
    auto s = std::make_unique<can::SocketCanTransport>();
    INTENTNAV_RETURN_IF_ERROR(s->Open(t.substr(10)));
    b->transport = std::move(s);
    return Status::Ok();
  }
  if (t.rfind("slcan:", 0) == 0 && t.size() > 6) {
    auto s = std::make_unique<can::SlcanTransport>();
    INTENTNAV_RETURN_IF_ERROR(s->Open(t.substr(6), c.slcan_bitrate));
    b->transport = std::move(s);
    return Status::Ok();
  }
  return Status(StatusCode::kInvalidArgument,
                "config.transport '" + t + "' is not socketcan:<interface>, slcan:<device> or sim");
}

Status BuildDriver(const intentnav_base_config& c, intentnav_base* b) {
  if (c.protocol == INTENTNAV_BASE_AGILEX) {
    can::AgilexDriverOptions d;
    can::SimulatedAgilexOptions so;
    d.odometry_track_width = so.track_width;
    d.omni = c.max_vy > 0.0;
    b->driver = std::make_unique<can::AgilexBaseDriver>(b->transport.get(), d);
    if (b->peer_transport) {
      b->sim_agilex = std::make_unique<can::SimulatedAgilexBase>(b->peer_transport.get(), so);
    }
    return Status::Ok();
  }
  return Status(StatusCode::kInvalidArgument,
                "config.protocol " + std::to_string(c.protocol) + " is not AGILEX (0)");
}

}  // namespace

extern "C" {

void intentnav_base_config_init(intentnav_base_config* c) {
  if (c == nullptr) return;
  std::memset(c, 0, sizeof *c);
  c->struct_size = sizeof *c;
  c->protocol = INTENTNAV_BASE_AGILEX;
  c->transport = "sim";
  c->slcan_bitrate = 500000;
  const can::BaseControllerOptions d;
  c->max_vx = d.limits.max_vx;
  c->max_vy = d.limits.max_vy;
  c->max_wz = d.limits.max_wz;
  c->max_ax = d.limits.max_ax;
  c->max_ay = d.limits.max_ay;
  c->max_aw = d.limits.max_aw;
  c->command_rate = d.command_rate;
  c->command_timeout = d.command_timeout;
  c->pose_timeout = d.pose_timeout;
  c->feedback_timeout = d.feedback_timeout;
}

intentnav_status intentnav_base_create(const intentnav_base_config* config, intentnav_base** out) {
  try {
    if (config == nullptr || out == nullptr)
      return Fail(nullptr, StatusCode::kNullArgument, "config or out is NULL");
    *out = nullptr;
    INTENTNAV_RECORD_IF_ERROR(
        nullptr,
        CheckStructSize(config, offsetof(intentnav_base_config, feedback_timeout) + sizeof(double),
                        "intentnav_base_config"));
    can::BaseControllerOptions o;
    INTENTNAV_RECORD_IF_ERROR(nullptr, ToOptions(*config, &o));
    auto b = std::make_unique<intentnav_base>();
    if (config->protocol != INTENTNAV_BASE_AGILEX &&
        config->protocol != INTENTNAV_BASE_CIA402_MECANUM)
      return Fail(nullptr, StatusCode::kInvalidArgument,
                  "config.protocol " + std::to_string(config->protocol) +
                      " is not AGILEX (0) or CIA402_MECANUM (1)");
    INTENTNAV_RECORD_IF_ERROR(nullptr, OpenTransport(*config, b.get()));
    INTENTNAV_RECORD_IF_ERROR(nullptr, BuildDriver(*config, b.get()));
    INTENTNAV_RECORD_IF_ERROR(nullptr,
                              can::BaseController::Create(b->driver.get(), o, &b->controller));
    *out = b.release();
    return INTENTNAV_OK;
  } catch (const std::bad_alloc&) {
    return Fail(nullptr, StatusCode::kOutOfMemory, "out of memory");
  } catch (...) {
    return Fail(nullptr, StatusCode::kInternal, "exception while creating the base");
  }
}

void intentnav_base_destroy(intentnav_base* base) {
  try {
    delete base;
  } catch (...) {
  }
}

const char* intentnav_base_last_error(const intentnav_base* base) {
  try {
    if (base == nullptr) return "base is NULL";
    std::lock_guard<std::mutex> lock(base->mutex);
    base->returned_error = base->last_error;
    return base->returned_error.c_str();
  } catch (...) {
    return "out of memory while reading the last error";
  }
}

intentnav_status intentnav_base_enable(intentnav_base* base, double now) {
  INTENTNAV_REQUIRE_BASE(base);
  try {
    std::lock_guard<std::mutex> lock(base->mutex);
    return RecordBase(base, base->driver->Enable(now));
    INTENTNAV_BASE_END(base)
  }

  intentnav_status intentnav_base_set_velocity(intentnav_base * base, double vx, double vy,
                                               double wz, double now) {
    INTENTNAV_REQUIRE_BASE(base);
    try {
      std::lock_guard<std::mutex> lock(base->mutex);
      return RecordBase(base, base->controller->SetVelocity({vx, vy, wz}, now));
      INTENTNAV_BASE_END(base)
    }

    intentnav_status intentnav_base_follow(intentnav_base * base, intentnav_navigator * navigator) {
      INTENTNAV_REQUIRE_BASE(base);
      try {
        std::lock_guard<std::mutex> lock(base->mutex);
        if (navigator == nullptr)
          return RecordBase(base, Status(StatusCode::kNullArgument, "navigator is NULL"));
        INTENTNAV_BASE_RECORD_IF_ERROR(base,
                                       base->controller->FollowNavigator(navigator->nav.get()));
        base->navigator = navigator;
        return INTENTNAV_OK;
        INTENTNAV_BASE_END(base)
      }

      intentnav_status intentnav_base_set_update(
          intentnav_base * base, const intentnav_update_result* update, double now) {
        INTENTNAV_REQUIRE_BASE(base);
        try {
          std::lock_guard<std::mutex> lock(base->mutex);
          if (update == nullptr)
            return RecordBase(base, Status(StatusCode::kNullArgument, "update is NULL"));
          INTENTNAV_BASE_RECORD_IF_ERROR(
              base,
              CheckStructSize(update,
                              offsetof(intentnav_update_result, candidate_count) + sizeof(int32_t),
                              "intentnav_update_result"));
          intentnav::runtime::UpdateResult u;
          INTENTNAV_BASE_RECORD_IF_ERROR(base, FromUpdateResult(*update, &u));
          return RecordBase(base, base->controller->SetUpdate(u, now));
          INTENTNAV_BASE_END(base)
        }

        intentnav_status intentnav_base_set_pose(intentnav_base * base, double x, double y,
                                                 double yaw, double stamp) {
          INTENTNAV_REQUIRE_BASE(base);
          try {
            std::lock_guard<std::mutex> lock(base->mutex);
            return RecordBase(base, base->controller->SetPose(Eigen::Vector2d(x, y), yaw, stamp));
            INTENTNAV_BASE_END(base)
          }

          intentnav_status intentnav_base_tick(intentnav_base * base, double now) {
            INTENTNAV_REQUIRE_BASE(base);
            try {
              std::lock_guard<std::mutex> lock(base->mutex);
              if (!std::isfinite(now))
                return RecordBase(base, Status(StatusCode::kNonFinite, "now is not finite"));
              // The simulated base runs first, so its feedback of this instant is on the bus.
              if (base->sim_agilex && !base->sim_silent) {
                if (base->sim_clock >= 0.0 && now < base->sim_clock)
                  return RecordBase(base,
                                    Status(StatusCode::kTimeBackwards, "tick time went backwards"));
                const double dt = base->sim_clock < 0.0 ? 0.0 : now - base->sim_clock;
                INTENTNAV_BASE_RECORD_IF_ERROR(base, base->sim_agilex->Step(now, dt));
              }
              if (base->sim_agilex) base->sim_clock = now;
              const Status s = base->controller->Tick(now);
              // Not ready is a state, reported in the status, not a failure of the tick.
              return s.code() == StatusCode::kNotReady ? INTENTNAV_OK : RecordBase(base, s);
              INTENTNAV_BASE_END(base)
            }

            intentnav_status intentnav_base_estop(intentnav_base * base, int32_t engaged,
                                                  double now) {
              INTENTNAV_REQUIRE_BASE(base);
              try {
                std::lock_guard<std::mutex> lock(base->mutex);
                return RecordBase(base, base->controller->Estop(engaged != 0, now));
                INTENTNAV_BASE_END(base)
              }

              intentnav_status intentnav_base_clear_fault(intentnav_base * base, double now) {
                INTENTNAV_REQUIRE_BASE(base);
                try {
                  std::lock_guard<std::mutex> lock(base->mutex);
                  return RecordBase(base, base->driver->ClearFault(now));
                  INTENTNAV_BASE_END(base)
                }

                intentnav_status intentnav_base_get_status(const intentnav_base* base,
                                                           intentnav_base_status* out) {
                  INTENTNAV_REQUIRE_BASE(base);
                  try {
                    std::lock_guard<std::mutex> lock(base->mutex);
                    if (out == nullptr)
                      return RecordBase(base, Status(StatusCode::kNullArgument, "status is NULL"));
                    INTENTNAV_BASE_RECORD_IF_ERROR(
                        base, CheckStructSize(out,
                                              offsetof(intentnav_base_status, bus_error_frames) +
                                                  sizeof(uint64_t),
                                              "intentnav_base_status"));
                    const can::BaseControllerStatus s = base->controller->status();
                    const can::BusHealth h = base->transport->Health();
                    intentnav_base_status r;
                    std::memset(&r, 0, sizeof r);
                    r.struct_size = out->struct_size;
                    r.state = static_cast<int32_t>(s.driver.state);
                    r.stop = static_cast<int32_t>(s.stop);
                    r.fault_code = s.driver.fault_code;
                    std::strncpy(r.fault, s.driver.fault.c_str(), sizeof r.fault - 1);
                    r.commanded_vx = s.commanded.vx;
                    r.commanded_vy = s.commanded.vy;
                    r.commanded_wz = s.commanded.wz;
                    r.measured_vx = s.driver.feedback.measured.vx;
                    r.measured_vy = s.driver.feedback.measured.vy;
                    r.measured_wz = s.driver.feedback.measured.wz;
                    r.odometry_x = s.driver.feedback.odometry.x;
                    r.odometry_y = s.driver.feedback.odometry.y;
                    r.odometry_yaw = s.driver.feedback.odometry.yaw;
                    r.last_feedback = s.driver.feedback.valid ? s.driver.feedback.stamp : -1.0;
                    r.commands_sent = s.commands_sent;
                    r.watchdog_trips = s.watchdog_trips;
                    r.last_trip_time = s.last_trip_time;
                    r.bus_state = static_cast<int32_t>(h.state);
                    r.bus_tx_frames = h.tx_frames;
                    r.bus_rx_frames = h.rx_frames;
                    r.bus_error_frames = h.error_frames;
                    // A caller built against an older, shorter struct gets the prefix it knows.
                    std::memcpy(out, &r, std::min<std::size_t>(out->struct_size, sizeof r));
                    out->struct_size = r.struct_size;
                    return INTENTNAV_OK;
                    INTENTNAV_BASE_END(base)
                  }

                  intentnav_status intentnav_base_sim_set(intentnav_base * base, int32_t condition,
                                                          int32_t active) {
                    INTENTNAV_REQUIRE_BASE(base);
                    try {
                      std::lock_guard<std::mutex> lock(base->mutex);
                      if (!base->sim_agilex)
                        return RecordBase(base, Status(StatusCode::kNotReady,
                                                       "not a simulated base (transport sim)"));
                      can::SimulatedAgilexBase& sim = *base->sim_agilex;
                      switch (condition) {
                        case INTENTNAV_BASE_SIM_RC_OVERRIDE:
                          sim.SetRcOverride(active != 0);
                          break;
                        case INTENTNAV_BASE_SIM_ESTOP:
                          sim.SetEstop(active != 0);
                          break;
                        case INTENTNAV_BASE_SIM_FAULT:
                          sim.InjectFault(active != 0 ? can::agilex::kErrMotorDriver : 0);
                          break;
                        case INTENTNAV_BASE_SIM_SILENT:
                          base->sim_silent = active != 0;
                          break;
                        case INTENTNAV_BASE_SIM_POWER_CYCLE:
                          sim.PowerCycle();
                          break;
                        default:
                          return RecordBase(base,
                                            Status(StatusCode::kInvalidArgument,
                                                   "sim condition " + std::to_string(condition) +
                                                       " is not RC_OVERRIDE..POWER_CYCLE (1..5)"));
                      }
                      return INTENTNAV_OK;
                      INTENTNAV_BASE_END(base)
                    }

                    intentnav_status intentnav_base_sim_velocity(
                        const intentnav_base* base, double* vx, double* vy, double* wz) {
                      INTENTNAV_REQUIRE_BASE(base);
                      try {
                        std::lock_guard<std::mutex> lock(base->mutex);
                        if (!base->sim_agilex)
                          return RecordBase(base, Status(StatusCode::kNotReady,
                                                         "not a simulated base (transport sim)"));
                        if (vx == nullptr || vy == nullptr || wz == nullptr)
                          return RecordBase(
                              base, Status(StatusCode::kNullArgument, "vx, vy or wz is NULL"));
                        const can::BodyTwist& v = base->sim_agilex->velocity();
                        *vx = v.vx;
                        *vy = v.vy;
                        *wz = v.wz;
                        return INTENTNAV_OK;
                        INTENTNAV_BASE_END(base)
                      }

                    }  // extern "C"
