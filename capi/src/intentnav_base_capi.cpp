// The C API of the CAN base controller: opens the transport named in the config (SocketCAN,
// slcan) or wraps a caller's transport plug-in, builds the protocol driver and the
// BaseController, and converts statuses. Same conventions as the navigator API: every entry
// point runs inside Guarded(), so no exception crosses the boundary, and a failure is kept
// as the base's last error.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>

#include "capi_internal.h"
#include "intentnav/can/base_config.h"
#include "intentnav/can/base_controller.h"
#include "intentnav/config/config_file.h"
#include "intentnav/config/echo.h"
#include "intentnav/core/log.h"
#include "output_buffer.h"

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
  std::unique_ptr<can::FrameTransport> transport;
  std::unique_ptr<can::BaseDriver> driver;
  std::unique_ptr<can::BaseController> controller;
  intentnav_can_transport plugin{};  // the caller's transport plug-in; send == NULL: none
};

namespace {

// A caller's intentnav_can_transport as the FrameTransport the drivers talk through.
class PluginTransport : public can::FrameTransport {
 public:
  explicit PluginTransport(const intentnav_can_transport& t) : t_(t) {
    health_.state = can::BusState::kActive;
  }
  ~PluginTransport() override { Close(); }
  const char* name() const override { return "plugin"; }
  Status Send(const can::CanFrame& f) override {
    if (closed_) return Status(StatusCode::kNotReady, "transport plug-in closed");
    if (!can::IsValid(f)) return Status(StatusCode::kInvalidArgument, "invalid CAN frame");
    intentnav_can_frame c{};
    c.id = f.id;
    c.extended = f.extended ? 1 : 0;
    c.remote = f.remote ? 1 : 0;
    c.dlc = f.dlc;
    std::memcpy(c.data, f.data.data(), sizeof c.data);
    const intentnav_status s = t_.send(t_.user, &c);
    if (s != INTENTNAV_OK) {
      ++health_.tx_dropped;
      return Status(ToCode(s), "transport plug-in send: " + std::string(intentnav_status_name(s)));
    }
    ++health_.tx_frames;
    return Status::Ok();
  }
  Status Receive(std::vector<can::CanFrame>* frames, std::size_t max_frames) override {
    if (frames == nullptr) return Status(StatusCode::kNullArgument, "frames is NULL");
    if (closed_) return Status::Ok();
    buffer_.resize(std::max<std::size_t>(max_frames, 1));
    std::size_t n = 0;
    const intentnav_status s = t_.receive(t_.user, buffer_.data(), max_frames, &n);
    if (s != INTENTNAV_OK)
      return Status(ToCode(s),
                    "transport plug-in receive: " + std::string(intentnav_status_name(s)));
    if (n > max_frames)
      return Status(StatusCode::kInvalidArgument,
                    "transport plug-in receive: count above capacity");
    for (std::size_t i = 0; i < n; ++i) {
      const intentnav_can_frame& c = buffer_[i];
      can::CanFrame f;
      f.id = c.id;
      f.extended = c.extended != 0;
      f.remote = c.remote != 0;
      f.dlc = c.dlc;
      std::memcpy(f.data.data(), c.data, sizeof c.data);
      if (!can::IsValid(f)) {
        ++health_.error_frames;
        continue;
      }
      frames->push_back(f);
      ++health_.rx_frames;
    }
    return Status::Ok();
  }
  can::BusHealth Health() const override {
    can::BusHealth h = health_;
    if (closed_) {
      h.state = can::BusState::kClosed;
    } else if (t_.bus_state != nullptr) {
      const int32_t b = t_.bus_state(t_.user);
      h.state = b >= 0 && b <= 4 ? static_cast<can::BusState>(b) : can::BusState::kActive;
    }
    return h;
  }
  void Close() override {
    if (closed_) return;
    closed_ = true;
    if (t_.close != nullptr) t_.close(t_.user);
  }
  Status Poll(double now) {
    if (closed_ || t_.poll == nullptr) return Status::Ok();
    const intentnav_status s = t_.poll(t_.user, now);
    if (s == INTENTNAV_OK) return Status::Ok();
    return Status(ToCode(s), "transport plug-in poll: " + std::string(intentnav_status_name(s)));
  }

 private:
  // A plug-in's status as a core status (an unknown value is the plug-in's bug: INTERNAL).
  static StatusCode ToCode(intentnav_status s) {
    const int v = static_cast<int>(s);
    return v >= INTENTNAV_ERROR_NULL_ARGUMENT && v <= kLastPinnedStatus ? static_cast<StatusCode>(v)
                                                                        : StatusCode::kInternal;
  }
  intentnav_can_transport t_;
  can::BusHealth health_;
  std::vector<intentnav_can_frame> buffer_;
  bool closed_ = false;
};

intentnav_status RecordBase(const intentnav_base& base, const Status& status) {
  if (status.ok()) return INTENTNAV_OK;
  const int code = static_cast<int>(status.code());
  if (code < INTENTNAV_ERROR_NULL_ARGUMENT || code > kLastPinnedStatus) {
    return RecordBase(base,
                      Status(StatusCode::kInternal,
                             "unmapped status " + std::to_string(code) + ": " + status.message()));
  }
  base.last_error = std::string(intentnav::StatusCodeName(status.code())) + ": " +
                    intentnav::config::Printable(status.message(), 512);
  intentnav::Log(intentnav::LogLevel::kDebug, base.last_error);
  return static_cast<intentnav_status>(code);
}

// Runs `body` (returning Status) under the base's lock with the exception firewall.
template <typename Base, typename Body>
intentnav_status Guarded(Base* base, Body&& body) {
  if (base == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "base is NULL");
  std::unique_lock<std::mutex> lock(base->mutex, std::defer_lock);
  try {
    lock.lock();
    return RecordBase(*base, body());
  } catch (const std::bad_alloc&) {
    return RecordBase(*base, Status(StatusCode::kOutOfMemory, "out of memory"));
  } catch (const std::exception& e) {
    return RecordBase(*base, Status(StatusCode::kInternal, std::string("exception: ") + e.what()));
  } catch (...) {
    return RecordBase(*base, Status(StatusCode::kInternal, "unknown exception"));
  }
}

Status ToOptions(const intentnav_base_config& c, can::BaseControllerOptions* o) {
  o->limits = {c.max_vx, c.max_vy, c.max_wz, c.max_ax, c.max_ay, c.max_aw};
  o->command_rate = c.command_rate;
  o->command_timeout = c.command_timeout;
  o->pose_timeout = c.pose_timeout;
  o->feedback_timeout = c.feedback_timeout;
  return can::BaseController::ValidateOptions(*o);
}

// The C config onto the typed BaseConfig; the drivers' own defaults for everything the C
// struct does not carry (a YAML base config sets those from C++).
Status ToBaseConfig(const intentnav_base_config& c, bool plugin, can::BaseConfig* out) {
  if (c.transport == nullptr && !plugin)
    return Status(StatusCode::kNullArgument, "config.transport is NULL");
  can::BaseConfig b;
  INTENTNAV_RETURN_IF_ERROR(can::ProtocolBaseConfig(c.protocol, c.max_vy > 0.0, &b));
  b.transport = c.transport != nullptr ? c.transport : "";
  b.slcan_bitrate = c.slcan_bitrate;
  INTENTNAV_RETURN_IF_ERROR(ToOptions(c, &b.controller));
  *out = std::move(b);
  return Status::Ok();
}

Status CheckPlugin(const intentnav_can_transport* t) {
  if (t == nullptr) return Status::Ok();
  INTENTNAV_RETURN_IF_ERROR(CheckStructSize(
      t, offsetof(intentnav_can_transport, close) + sizeof t->close, "intentnav_can_transport"));
  if (t->send == nullptr || t->receive == nullptr)
    return Status(StatusCode::kNullArgument, "transport plug-in send or receive is NULL");
  return Status::Ok();
}

// Opens config.transport, or wraps `plugin` when given (then config.transport is ignored).
Status Build(const can::BaseConfig& config, const intentnav_can_transport* plugin,
             intentnav_base* b) {
  if (plugin != nullptr) {
    b->plugin = *plugin;
    b->transport = std::make_unique<PluginTransport>(*plugin);
  } else {
    Status s = can::OpenCanTransport(config.transport, config.slcan_bitrate, &b->transport);
    if (s.code() == StatusCode::kInvalidArgument)
      return Status(s.code(), "config." + s.message() + " (or a transport plug-in)");
    INTENTNAV_RETURN_IF_ERROR(s);
  }
  INTENTNAV_RETURN_IF_ERROR(can::CreateBaseDriver(config, b->transport.get(), &b->driver));
  return can::BaseController::Create(b->driver.get(), config.controller, &b->controller);
}

Status Tick(intentnav_base* base, double now) {
  if (!std::isfinite(now)) return Status(StatusCode::kNonFinite, "now is not finite");
  // A plug-in's poll runs first, so a simulated peer's feedback of this instant is on the bus.
  if (base->plugin.send != nullptr)
    INTENTNAV_RETURN_IF_ERROR(static_cast<PluginTransport*>(base->transport.get())->Poll(now));
  const Status s = base->controller->Tick(now);
  // Not ready is a state, reported by get_status, not a failure of the tick.
  return s.code() == StatusCode::kNotReady ? Status::Ok() : s;
}

void FillStatus(const intentnav_base& base, intentnav_base_status* r) {
  const can::BaseControllerStatus s = base.controller->status();
  const can::BusHealth h = base.transport->Health();
  r->state = static_cast<int32_t>(s.driver.state);
  r->stop = static_cast<int32_t>(s.stop);
  r->fault_code = s.driver.fault_code;
  std::strncpy(r->fault, s.driver.fault.c_str(), sizeof r->fault - 1);
  r->commanded_vx = s.commanded.vx;
  r->commanded_vy = s.commanded.vy;
  r->commanded_wz = s.commanded.wz;
  r->measured_vx = s.driver.feedback.measured.vx;
  r->measured_vy = s.driver.feedback.measured.vy;
  r->measured_wz = s.driver.feedback.measured.wz;
  r->odometry_x = s.driver.feedback.odometry.x;
  r->odometry_y = s.driver.feedback.odometry.y;
  r->odometry_yaw = s.driver.feedback.odometry.yaw;
  r->last_feedback = s.driver.feedback.valid ? s.driver.feedback.stamp : -1.0;
  r->commands_sent = s.commands_sent;
  r->watchdog_trips = s.watchdog_trips;
  r->last_trip_time = s.last_trip_time;
  r->bus_state = static_cast<int32_t>(h.state);
  r->bus_tx_frames = h.tx_frames;
  r->bus_rx_frames = h.rx_frames;
  r->bus_error_frames = h.error_frames;
}

// The create functions' shared body: version, config (struct or file), transport, build.
template <typename ToConfig>
intentnav_status Create(uint32_t api_version, const intentnav_can_transport* plugin,
                        ToConfig&& to_config, intentnav_base** out) {
  try {
    *out = nullptr;
    INTENTNAV_RECORD_IF_ERROR(nullptr, CheckVersion(api_version));
    INTENTNAV_RECORD_IF_ERROR(nullptr, CheckPlugin(plugin));
    can::BaseConfig bc;
    INTENTNAV_RECORD_IF_ERROR(nullptr, to_config(&bc));
    auto b = std::make_unique<intentnav_base>();
    INTENTNAV_RECORD_IF_ERROR(nullptr, Build(bc, plugin, b.get()));
    *out = b.release();
    return INTENTNAV_OK;
  } catch (const std::bad_alloc&) {
    return Fail(nullptr, StatusCode::kOutOfMemory, "out of memory");
  } catch (...) {
    return Fail(nullptr, StatusCode::kInternal, "exception while creating the base");
  }
}

intentnav_status CreateFromStruct(const intentnav_base_config* config,
                                  const intentnav_can_transport* plugin, uint32_t api_version,
                                  intentnav_base** out) {
  if (config == nullptr || out == nullptr)
    return Fail(nullptr, StatusCode::kNullArgument, "config or out is NULL");
  return Create(
      api_version, plugin,
      [&](can::BaseConfig* bc) {
        INTENTNAV_RETURN_IF_ERROR(CheckStructSize(
            config, offsetof(intentnav_base_config, feedback_timeout) + sizeof(double),
            "intentnav_base_config"));
        return ToBaseConfig(*config, plugin != nullptr, bc);
      },
      out);
}

intentnav_status CreateFromFile(const char* path, const intentnav_can_transport* plugin,
                                uint32_t api_version, intentnav_base** out) {
  if (path == nullptr || out == nullptr)
    return Fail(nullptr, StatusCode::kNullArgument, "path or out is NULL");
  return Create(
      api_version, plugin,
      [&](can::BaseConfig* bc) {
        // The same bounded, regular-file-only read as navigator configuration files.
        std::string text;
        INTENTNAV_RETURN_IF_ERROR(intentnav::config::ReadConfigFile(path, &text));
        return can::ParseBaseConfig(text, bc);
      },
      out);
}

}  // namespace

extern "C" {

void intentnav_base_config_init(intentnav_base_config* c) {
  if (c == nullptr) return;
  std::memset(c, 0, sizeof *c);
  c->struct_size = sizeof *c;
  c->protocol = INTENTNAV_BASE_AGILEX;
  c->transport = "socketcan:can0";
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

intentnav_status intentnav_base_create(const intentnav_base_config* config, uint32_t api_version,
                                       intentnav_base** out) {
  return CreateFromStruct(config, nullptr, api_version, out);
}

intentnav_status intentnav_base_create_with_transport(const intentnav_base_config* config,
                                                      const intentnav_can_transport* transport,
                                                      uint32_t api_version, intentnav_base** out) {
  if (transport == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "transport is NULL");
  return CreateFromStruct(config, transport, api_version, out);
}

intentnav_status intentnav_base_create_from_file(const char* path, uint32_t api_version,
                                                 intentnav_base** out) {
  return CreateFromFile(path, nullptr, api_version, out);
}

intentnav_status intentnav_base_create_from_file_with_transport(
    const char* path, const intentnav_can_transport* transport, uint32_t api_version,
    intentnav_base** out) {
  if (transport == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "transport is NULL");
  return CreateFromFile(path, transport, api_version, out);
}

void intentnav_base_destroy(intentnav_base* base) {
  try {
    delete base;
  } catch (...) {
    // Destructors do not throw; the firewall stays anyway.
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
  return Guarded(base, [&] { return base->driver->Enable(now); });
}

intentnav_status intentnav_base_set_velocity(intentnav_base* base, double vx, double vy, double wz,
                                             double now) {
  return Guarded(base, [&] { return base->controller->SetVelocity({vx, vy, wz}, now); });
}

intentnav_status intentnav_base_follow(intentnav_base* base, intentnav_navigator* navigator) {
  return Guarded(base, [&] {
    if (navigator == nullptr) return Status(StatusCode::kNullArgument, "navigator is NULL");
    return base->controller->FollowNavigator(navigator->nav.get());
  });
}

intentnav_status intentnav_base_set_update(intentnav_base* base,
                                           const intentnav_update_result* update, double now) {
  return Guarded(base, [&] {
    if (update == nullptr) return Status(StatusCode::kNullArgument, "update is NULL");
    INTENTNAV_RETURN_IF_ERROR(CheckStructSize(
        update, offsetof(intentnav_update_result, candidate_count) + sizeof(int32_t),
        "intentnav_update_result"));
    intentnav::runtime::UpdateResult u;
    INTENTNAV_RETURN_IF_ERROR(FromUpdateResult(*update, &u));
    return base->controller->SetUpdate(u, now);
  });
}

intentnav_status intentnav_base_set_pose(intentnav_base* base, double x, double y, double yaw,
                                         double stamp) {
  return Guarded(base,
                 [&] { return base->controller->SetPose(Eigen::Vector2d(x, y), yaw, stamp); });
}

intentnav_status intentnav_base_tick(intentnav_base* base, double now) {
  return Guarded(base, [&] { return Tick(base, now); });
}

intentnav_status intentnav_base_estop(intentnav_base* base, int32_t engaged, double now) {
  return Guarded(base, [&] { return base->controller->Estop(engaged != 0, now); });
}

intentnav_status intentnav_base_clear_fault(intentnav_base* base, double now) {
  return Guarded(base, [&] { return base->driver->ClearFault(now); });
}

intentnav_status intentnav_base_get_status(const intentnav_base* base, intentnav_base_status* out) {
  return Guarded(base, [&] {
    if (out == nullptr) return Status(StatusCode::kNullArgument, "status is NULL");
    INTENTNAV_RETURN_IF_ERROR(
        CheckStructSize(out, offsetof(intentnav_base_status, bus_error_frames) + sizeof(uint64_t),
                        "intentnav_base_status"));
    intentnav_base_status r;
    std::memset(&r, 0, sizeof r);
    FillStatus(*base, &r);
    // A caller built against an older, shorter struct gets the prefix it knows.
    CopyOut(out, r);
    return Status::Ok();
  });
}

}  // extern "C"
