// Shared by libintentnav-sim-dds's C API sources (intentnav_sim_dds.h): this library's own
// per-thread last error, the exception firewall and the bounded waits of the wait_for_*
// calls. The domain conversion and struct helpers come from libintentnav-dds's private
// dds_capi_internal.h (the same rules for the same structs). Private: never installed.
#pragma once

#include <chrono>
#include <cmath>
#include <exception>
#include <new>
#include <string>
#include <thread>

#include "dds_capi_internal.h"
#include "intentnav/core/status.h"
#include "intentnav/intentnav_sim_dds.h"

namespace intentnav::sim_dds_capi {

using intentnav::Status;
using intentnav::StatusCode;

// Records a failed status as this thread's last error and returns its C value; OK passes.
intentnav_status Record(const Status& status);

// Runs `body` (returning Status) with the exception firewall.
template <typename Body>
intentnav_status Guarded(Body&& body) {
  try {
    return Record(body());
  } catch (const std::bad_alloc&) {
    return Record(Status(StatusCode::kOutOfMemory, "out of memory"));
  } catch (const std::exception& e) {
    return Record(Status(StatusCode::kInternal, std::string("exception: ") + e.what()));
  } catch (...) {
    return Record(Status(StatusCode::kInternal, "unknown exception"));
  }
}

// INVALID_ARGUMENT / NON_FINITE for a wait bound outside [0, 60] s.
Status CheckTimeout(double timeout_s);

// Calls `done` every 100 us until it holds or timeout_s of wall time passed; TIMEOUT with
// `what` then. `done` may itself fail (its Status is returned).
template <typename Done>
Status WaitBounded(double timeout_s, const char* what, Done&& done) {
  INTENTNAV_RETURN_IF_ERROR(CheckTimeout(timeout_s));
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    bool ok = false;
    INTENTNAV_RETURN_IF_ERROR(done(&ok));
    if (ok) return Status::Ok();
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= timeout_s)
      return Status(StatusCode::kTimeout, std::string("timed out waiting for ") + what);
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

// The episode's status as a Status (its message from intentnav_sim_last_error).
Status FromSim(intentnav_status code, const char* what);

}  // namespace intentnav::sim_dds_capi
