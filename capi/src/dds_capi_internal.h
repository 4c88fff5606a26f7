// Shared by the translation units of libintentnav-dds's C API (intentnav_dds.h): the
// ROS 2 objects (intentnav_dds_ros2_capi.cpp) and the Unitree client
// (intentnav_dds_unitree_capi.cpp). Same conventions as libintentnav's C API
// (capi_internal.h): every entry point runs inside a firewall (no exception crosses the
// boundary), a failure is kept as the handle's last error (or this thread's, for creates),
// structs are checked against their first layout. libintentnav-dds carries its own copies of
// the few core sources it needs (status, log, config reading) and calls libintentnav only
// through intentnav.h (intentnav_navigator_push_pose, intentnav_last_error), so these helpers
// repeat a few of capi_internal.h's. Private: never installed.
#pragma once

#include "intentnav/intentnav_dds.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <thread>

#include "intentnav/config/config_file.h"
#include "intentnav/config/echo.h"
#include "intentnav/core/log.h"
#include "intentnav/dds/dds_config.h"
#include "intentnav/dds/g1_loco_client.h"
#include "intentnav/dds/go2_sport_client.h"
#include "intentnav/dds/motion_streamer.h"
#include "intentnav/dds/participant.h"
#include "intentnav/dds/ros2_odometry_subscriber.h"
#include "intentnav/dds/ros2_waypoint_publisher.h"
#include "intentnav/dds/unitree_api.h"

namespace intentnav::dds_capi {

using intentnav::Status;
using intentnav::StatusCode;
namespace dds = intentnav::dds;

static_assert(static_cast<int>(StatusCode::kModuleVersion) == INTENTNAV_ERROR_MODULE_VERSION,
              "pinned");

// The handle part every object shares: its lock and last error.
struct HandleBase {
  mutable std::mutex mutex;  // serialises calls on this handle
  mutable std::string last_error, returned_error;
};

constexpr int kLastPinnedStatus = INTENTNAV_ERROR_MODULE_VERSION;
constexpr std::size_t kMaxMessageBytes = 512;

inline thread_local std::string t_handleless_error;
inline thread_local std::string t_returned_error;

// The pinned C value of a status (INTERNAL for an unmapped one) and its message.
inline intentnav_status ToC(const Status& status, std::string* message) {
  int code = static_cast<int>(status.code());
  std::string text = status.message();
  if (code < INTENTNAV_ERROR_NULL_ARGUMENT || code > kLastPinnedStatus) {
    text = "unmapped status " + std::to_string(code) + ": " + text;
    code = INTENTNAV_ERROR_INTERNAL;
  }
  *message = std::string(intentnav::StatusCodeName(static_cast<StatusCode>(code))) + ": " +
             intentnav::config::Printable(text, kMaxMessageBytes);
  intentnav::Log(intentnav::LogLevel::kDebug, *message);
  return static_cast<intentnav_status>(code);
}

inline intentnav_status Record(const HandleBase* handle, const Status& status) {
  if (status.ok()) return INTENTNAV_OK;
  return ToC(status, handle != nullptr ? &handle->last_error : &t_handleless_error);
}

// Runs `body` (returning Status) under the handle's lock with the exception firewall.
template <typename Handle, typename Body>
intentnav_status Guarded(Handle* handle, const char* name, Body&& body) {
  if (handle == nullptr) {
    return Record(nullptr, Status(StatusCode::kNullArgument, std::string(name) + " is NULL"));
  }
  std::unique_lock<std::mutex> lock(handle->mutex, std::defer_lock);
  try {
    lock.lock();
    return Record(handle, body());
  } catch (const std::bad_alloc&) {
    return Record(handle, Status(StatusCode::kOutOfMemory, "out of memory"));
  } catch (const std::exception& e) {
    return Record(handle, Status(StatusCode::kInternal, std::string("exception: ") + e.what()));
  } catch (...) {
    return Record(handle, Status(StatusCode::kInternal, "unknown exception"));
  }
}

// A create: `body` returns Status; failures are this thread's last error.
template <typename Body>
intentnav_status GuardedCreate(Body&& body) {
  try {
    return Record(nullptr, body());
  } catch (const std::bad_alloc&) {
    return Record(nullptr, Status(StatusCode::kOutOfMemory, "out of memory"));
  } catch (const std::exception& e) {
    return Record(nullptr, Status(StatusCode::kInternal, std::string("exception: ") + e.what()));
  } catch (...) {
    return Record(nullptr, Status(StatusCode::kInternal, "unknown exception"));
  }
}

inline Status CheckVersion(uint32_t api_version);

// A create: version check, the configuration from `fill` (struct, YAML text or file), the
// handle from `build`; *out is NULL on any failure.
template <typename Handle, typename Fill, typename Build>
intentnav_status CreateHandle(uint32_t api_version, Handle** out, Fill&& fill, Build&& build) {
  return GuardedCreate([&] {
    if (out == nullptr) return Status(StatusCode::kNullArgument, "out is NULL");
    *out = nullptr;
    INTENTNAV_RETURN_IF_ERROR(CheckVersion(api_version));
    dds::DdsConfig c;
    INTENTNAV_RETURN_IF_ERROR(fill(&c));
    std::unique_ptr<Handle> h;
    INTENTNAV_RETURN_IF_ERROR(build(c, &h));
    *out = h.release();
    return Status::Ok();
  });
}

template <typename Handle>
const char* LastError(const Handle* handle) {
  try {
    if (handle == nullptr) {
      t_returned_error = t_handleless_error;
      return t_returned_error.c_str();
    }
    std::lock_guard<std::mutex> lock(handle->mutex);
    handle->returned_error = handle->last_error;
    return handle->returned_error.c_str();
  } catch (...) {
    return "out of memory while reading the last error";
  }
}

inline Status CheckVersion(uint32_t api_version) {
  const uint32_t major = api_version / 10000, minor = (api_version / 100) % 100;
  if (major != INTENTNAV_VERSION_MAJOR || minor > INTENTNAV_VERSION_MINOR) {
    return Status(StatusCode::kVersionMismatch,
                  "caller built against API " + std::to_string(api_version) +
                      ", libintentnav-dds is " + std::to_string(INTENTNAV_VERSION_NUMBER) +
                      " (same major and a library minor at least the caller's are required)");
  }
  return Status::Ok();
}

template <typename T>
Status CheckStructSize(const T* s, std::size_t v0_end, const char* name) {
  if (s->struct_size < v0_end) {
    return Status(StatusCode::kStructSize, std::string(name) + ".struct_size is " +
                                               std::to_string(s->struct_size) +
                                               ", below the minimum " + std::to_string(v0_end));
  }
  return Status::Ok();
}

// A caller's output struct: the prefix it knows is written, struct_size kept.
template <typename T>
void CopyOut(T* dst, T value) {
  value.struct_size = dst->struct_size;
  std::memcpy(dst, &value, std::min<std::size_t>(dst->struct_size, sizeof(T)));
}

inline void CopyText(char* dst, std::size_t capacity, const std::string& src) {
  const std::size_t n = std::min(src.size(), capacity - 1);
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

// Rule violations of a C struct are INVALID_ARGUMENT (the loader's CONFIG_INVALID_VALUE,
// whose message names the key, which is also the field).
inline Status AsArgument(Status s) {
  if (s.code() == StatusCode::kConfigInvalidValue)
    return Status(StatusCode::kInvalidArgument, "config: " + s.message());
  return s;
}

inline Status FromDomain(const intentnav_dds_domain& d, dds::DomainOptions* o) {
  o->domain_id = d.domain_id;
  o->network_interface = d.network_interface != nullptr ? d.network_interface : "";
  o->allow_multicast = d.allow_multicast != 0;
  o->peers.clear();
  if (d.peers != nullptr) {
    const std::string all = d.peers;
    std::size_t start = 0;
    while (start <= all.size() && !all.empty()) {
      const std::size_t comma = std::min(all.find(',', start), all.size());
      std::string peer = all.substr(start, comma - start);
      const std::size_t first = peer.find_first_not_of(" \t");
      const std::size_t last = peer.find_last_not_of(" \t");
      peer = first == std::string::npos ? std::string() : peer.substr(first, last - first + 1);
      o->peers.push_back(peer);
      start = comma + 1;
    }
  }
  o->discovery_tag = d.discovery_tag != nullptr ? d.discovery_tag : "";
  return Status::Ok();
}

inline void InitDomain(intentnav_dds_domain* d) {
  const dds::DomainOptions o;
  d->domain_id = o.domain_id;
  d->network_interface = "";
  d->allow_multicast = o.allow_multicast ? 1 : 0;
  d->peers = "";
  d->discovery_tag = "";
}

inline Status RequireString(const char* s, const char* field) {
  if (s == nullptr)
    return Status(StatusCode::kNullArgument, std::string("config.") + field + " is NULL");
  return Status::Ok();
}

// The YAML path shared by the three objects: a bounded file read, then strict parsing.
inline Status ConfigFromYaml(const char* text, dds::DdsConfig* out) {
  return dds::ParseDdsConfig(text != nullptr ? text : "", out);
}

inline Status ConfigFromFile(const char* path, dds::DdsConfig* out) {
  if (path == nullptr) return Status(StatusCode::kNullArgument, "path is NULL");
  std::string text;
  INTENTNAV_RETURN_IF_ERROR(intentnav::config::ReadConfigFile(path, &text));
  return dds::ParseDdsConfig(text, out);
}

inline Status CheckStamp(double stamp, double previous, const char* what) {
  if (!std::isfinite(stamp))
    return Status(StatusCode::kNonFinite, std::string(what) + " stamp is not finite");
  if (stamp < 0.0 || stamp >= 2147483648.0)
    return Status(StatusCode::kInvalidArgument,
                  std::string(what) + " stamp is outside [0, 2^31) s");
  if (stamp < previous) {
    return Status(StatusCode::kTimeBackwards,
                  std::string(what) + " stamp " + std::to_string(stamp) +
                      " s before the previous " + std::to_string(previous) + " s");
  }
  return Status::Ok();
}

inline Status CheckNow(double now, double previous) {
  if (!std::isfinite(now)) return Status(StatusCode::kNonFinite, "now is not finite");
  if (now < previous) {
    return Status(
        StatusCode::kTimeBackwards,
        "now " + std::to_string(now) + " s before the previous " + std::to_string(previous) + " s");
  }
  return Status::Ok();
}

}  // namespace intentnav::dds_capi
