// Shared by the simulator's C API sources: this library's own last error (it does not use
// libintentnav's), the version handshake and the exception firewall. Private.
#pragma once

#include <cstddef>
#include <exception>
#include <new>
#include <string>

#include "intentnav/core/status.h"
#include "intentnav/intentnav_sim.h"

namespace intentnav::sim::capi {

// Records a failed status as this thread's last error and returns its C value; OK passes.
intentnav_status Record(const Status& status);

// VERSION_MISMATCH unless the caller's major equals the library's and its minor is not newer.
Status CheckVersion(uint32_t api_version);

// STRUCT_SIZE when a caller's struct is shorter than its first released layout.
template <typename T>
Status CheckStructSize(const T* s, std::size_t v0_end, const char* name) {
  if (s->struct_size >= v0_end) return Status::Ok();
  return Status(StatusCode::kStructSize, std::string(name) + ".struct_size is " +
                                             std::to_string(s->struct_size) +
                                             ", below the minimum " + std::to_string(v0_end));
}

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

}  // namespace intentnav::sim::capi
