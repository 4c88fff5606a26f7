// The C API's errors, logging and version: pinned status values, the per-handle (or
// per-thread) last error that every failed call records, the log callback, and the
// header/library version check that create refuses a mismatch with.
#include <mutex>
#include <string>

#include "capi_internal.h"
#include "intentnav/config/echo.h"
#include "intentnav/core/log.h"
#include "intentnav/core/status.h"
#include "intentnav/intentnav.h"

using intentnav::Status;
using intentnav::StatusCode;
using namespace intentnav::capi;

namespace {

// Status values are the same numbers on both sides of the boundary.
static_assert(static_cast<int>(StatusCode::kNotReady) == INTENTNAV_ERROR_NOT_READY, "pinned");
static_assert(static_cast<int>(StatusCode::kInternal) == INTENTNAV_ERROR_INTERNAL, "pinned");
static_assert(static_cast<int>(StatusCode::kStructSize) == INTENTNAV_ERROR_STRUCT_SIZE, "pinned");
static_assert(static_cast<int>(StatusCode::kTimeJump) == INTENTNAV_ERROR_TIME_JUMP, "pinned");
static_assert(static_cast<int>(StatusCode::kConfigFileRejected) ==
                  INTENTNAV_ERROR_CONFIG_FILE_REJECTED,
              "pinned");
static_assert(static_cast<int>(StatusCode::kModuleNotFound) == INTENTNAV_ERROR_MODULE_NOT_FOUND,
              "pinned");
static_assert(static_cast<int>(StatusCode::kModuleVersion) == INTENTNAV_ERROR_MODULE_VERSION,
              "pinned");
static_assert(static_cast<int>(StatusCode::kUnknownCategory) == INTENTNAV_ERROR_UNKNOWN_CATEGORY,
              "pinned");
static_assert(static_cast<int>(StatusCode::kTimeout) == INTENTNAV_ERROR_TIMEOUT, "pinned");
static_assert(static_cast<int>(StatusCode::kSelectorFailed) == INTENTNAV_ERROR_SELECTOR_FAILED,
              "pinned");

}  // namespace

namespace intentnav::capi {

Status CheckVersion(uint32_t api_version) {
  const uint32_t major = api_version / 10000, minor = (api_version / 100) % 100;
  if (major != INTENTNAV_VERSION_MAJOR || minor > INTENTNAV_VERSION_MINOR) {
    return Status(StatusCode::kVersionMismatch,
                  "caller built against API " + std::to_string(api_version) + ", library is " +
                      std::to_string(INTENTNAV_VERSION_NUMBER) +
                      " (same major and a library minor at least the caller's are required)");
  }
  return Status::Ok();
}

thread_local std::string t_handleless_error;
thread_local std::string t_returned_error;

namespace {
constexpr std::size_t kMaxMessageBytes = 512;
}  // namespace

intentnav_status Record(const intentnav_navigator* handle, const Status& status) {
  if (status.ok()) return INTENTNAV_OK;
  const int code = static_cast<int>(status.code());
  if (code < INTENTNAV_ERROR_NULL_ARGUMENT || code > kLastPinnedStatus) {
    // A core code the C API does not know yet: never hand out an unpinned value.
    return Record(handle, Status(StatusCode::kInternal, "unmapped status " + std::to_string(code) +
                                                            ": " + status.message()));
  }
  // Last line of defence: whatever a message quotes reaches logs as printable ASCII, and
  // no message grows without bound (echoes are cut to 64 bytes where they are made).
  const std::string text = std::string(intentnav::StatusCodeName(status.code())) + ": " +
                           intentnav::config::Printable(status.message(), kMaxMessageBytes);
  if (handle != nullptr) {
    std::lock_guard<std::mutex> lock(handle->mutex);
    handle->last_error = text;
  } else {
    t_handleless_error = text;
  }
  intentnav::Log(intentnav::LogLevel::kDebug, text);
  return static_cast<intentnav_status>(status.code());
}

intentnav_status Fail(const intentnav_navigator* handle, StatusCode code, std::string message) {
  return Record(handle, Status(code, std::move(message)));
}

}  // namespace intentnav::capi

extern "C" {

uint32_t intentnav_version(void) { return INTENTNAV_VERSION_NUMBER; }

const char* intentnav_version_string(void) {
#define INTENTNAV_STR2(x) #x
#define INTENTNAV_STR(x) INTENTNAV_STR2(x)
  return INTENTNAV_STR(INTENTNAV_VERSION_MAJOR) "." INTENTNAV_STR(
      INTENTNAV_VERSION_MINOR) "." INTENTNAV_STR(INTENTNAV_VERSION_PATCH);
}

const char* intentnav_status_name(intentnav_status status) {
  if (status < INTENTNAV_OK || status > kLastPinnedStatus) return "UNKNOWN_STATUS";
  return intentnav::StatusCodeName(static_cast<StatusCode>(status));
}

const char* intentnav_last_error(const intentnav_navigator* navigator) {
  try {
    if (navigator == nullptr) {
      t_returned_error = t_handleless_error;
    } else {
      std::lock_guard<std::mutex> lock(navigator->mutex);
      t_returned_error = navigator->last_error;
    }
    return t_returned_error.c_str();
  } catch (...) {
    return "out of memory while reading the last error";
  }
}

intentnav_status intentnav_set_log_callback(intentnav_log_fn fn, void* user_data,
                                            int32_t min_level) {
  INTENTNAV_CAPI_BEGIN
  if (min_level < INTENTNAV_LOG_DEBUG || min_level > INTENTNAV_LOG_ERROR) {
    return Fail(nullptr, StatusCode::kInvalidArgument,
                "log level " + std::to_string(min_level) + " is outside DEBUG (0) .. ERROR (3)");
  }
  intentnav::LogSink sink;
  if (fn != nullptr) {
    sink = [fn, user_data](intentnav::LogLevel level, const std::string& message) {
      fn(static_cast<int32_t>(level), message.c_str(), user_data);
    };
  }
  intentnav::SetLogSink(std::move(sink), static_cast<intentnav::LogLevel>(min_level));
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(nullptr)
}

}  // extern "C"
