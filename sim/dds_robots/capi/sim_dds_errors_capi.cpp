// libintentnav-sim-dds's version, last error and the helpers every object shares.
#include <string>

#include "intentnav/config/echo.h"
#include "sim_dds_capi_internal.h"

namespace intentnav::sim_dds_capi {
namespace {
thread_local std::string t_last_error;
thread_local std::string t_returned_error;
constexpr std::size_t kMaxMessageBytes = 512;
}  // namespace

intentnav_status Record(const Status& status) {
  if (status.ok()) return INTENTNAV_OK;
  std::string message;
  const intentnav_status code = dds_capi::ToC(status, &message);
  t_last_error = std::move(message);
  return code;
}

Status CheckTimeout(double timeout_s) {
  if (!std::isfinite(timeout_s)) return Status(StatusCode::kNonFinite, "timeout_s is not finite");
  if (timeout_s < 0.0 || timeout_s > 60.0)
    return Status(StatusCode::kInvalidArgument, "timeout_s must be in [0, 60]");
  return Status::Ok();
}

Status FromSim(intentnav_status code, const char* what) {
  if (code == INTENTNAV_OK) return Status::Ok();
  return Status(
      static_cast<StatusCode>(code),
      std::string(what) + ": " + config::Printable(intentnav_sim_last_error(), kMaxMessageBytes));
}

}  // namespace intentnav::sim_dds_capi

using namespace intentnav::sim_dds_capi;

uint32_t intentnav_sim_dds_version(void) { return INTENTNAV_VERSION_NUMBER; }

const char* intentnav_sim_dds_last_error(void) {
  try {
    t_returned_error = t_last_error;
    return t_returned_error.c_str();
  } catch (...) {
    return "out of memory while reading the last error";
  }
}
