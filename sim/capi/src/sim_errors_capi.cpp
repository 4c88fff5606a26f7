// The simulator C API's last error and version handshake.
#include <string>

#include "sim_capi_internal.h"

namespace intentnav::sim::capi {
namespace {

thread_local std::string t_last_error;
thread_local std::string t_returned_error;

}  // namespace

intentnav_status Record(const Status& status) {
  if (status.ok()) return INTENTNAV_OK;
  int code = static_cast<int>(status.code());
  std::string message = status.message();
  if (code < INTENTNAV_ERROR_NULL_ARGUMENT || code > INTENTNAV_ERROR_MODULE_VERSION) {
    message = "unmapped status " + std::to_string(code) + ": " + message;
    code = INTENTNAV_ERROR_INTERNAL;
  }
  t_last_error =
      std::string(StatusCodeName(static_cast<StatusCode>(code))) + ": " + message.substr(0, 512);
  return static_cast<intentnav_status>(code);
}

Status CheckVersion(uint32_t api_version) {
  const uint32_t major = api_version / 10000, minor = (api_version / 100) % 100;
  if (major != INTENTNAV_VERSION_MAJOR || minor > INTENTNAV_VERSION_MINOR) {
    return Status(StatusCode::kVersionMismatch,
                  "caller built against API " + std::to_string(api_version) +
                      ", libintentnav-sim is " + std::to_string(INTENTNAV_VERSION_NUMBER));
  }
  return Status::Ok();
}

}  // namespace intentnav::sim::capi

extern "C" {

uint32_t intentnav_sim_version(void) { return INTENTNAV_VERSION_NUMBER; }

const char* intentnav_sim_last_error(void) {
  try {
    intentnav::sim::capi::t_returned_error = intentnav::sim::capi::t_last_error;
    return intentnav::sim::capi::t_returned_error.c_str();
  } catch (...) {
    return "out of memory while reading the last error";
  }
}

}  // extern "C"
