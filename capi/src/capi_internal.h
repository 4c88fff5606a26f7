// Shared by the C API's translation units (one per object: the navigator's lifecycle,
// ingest, decision loop, queries, selector plug-in and follower, and the base controller):
// the navigator handle, last-error recording, struct-size checks, the conversions more than
// one of them needs, and the exception firewall. Private: never installed.
#pragma once

#include <cmath>
#include <cstddef>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/intentnav.h"
#include "intentnav/runtime/navigator.h"

struct intentnav_navigator {
  std::unique_ptr<intentnav::runtime::Navigator> nav;
  mutable std::mutex mutex;  // guards last_error and frontiers
  mutable std::string last_error;
  std::vector<intentnav::frontier::Frontier> frontiers;
};

namespace intentnav::capi {

// The highest pinned status value: anything above it is unmapped (INTERNAL / UNKNOWN_STATUS).
constexpr int kLastPinnedStatus = INTENTNAV_ERROR_MODULE_VERSION;

// This thread's errors of calls without a handle, and the copy intentnav_last_error returns.
extern thread_local std::string t_handleless_error;
extern thread_local std::string t_returned_error;

// Records a failed status as the handle's (or this thread's) last error and returns its
// pinned C value; OK passes through.
intentnav_status Record(const intentnav_navigator* handle, const Status& status);
intentnav_status Fail(const intentnav_navigator* handle, StatusCode code, std::string message);

// Checks a caller struct's struct_size against the first released layout (`v0_end`).
template <typename T>
Status CheckStructSize(const T* s, std::size_t v0_end, const char* name) {
  if (s->struct_size < v0_end) {
    return Status(StatusCode::kStructSize, std::string(name) + ".struct_size is " +
                                               std::to_string(s->struct_size) +
                                               ", below the minimum " + std::to_string(v0_end));
  }
  return Status::Ok();
}

// VERSION_MISMATCH unless the caller's major equals the library's and its minor is not newer.
Status CheckVersion(uint32_t api_version);

// A caller's update result back to the C++ form (for the follower and the base controller).
Status FromUpdateResult(const intentnav_update_result& u, runtime::UpdateResult* out);

// Whether all `n` values are finite (ingest and follower options refuse NaN and inf).
inline bool Finite(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

// A decision's candidate as the C struct (for the candidate getter and the selector
// plug-in); chosen, probability and followed are left 0 for the caller to fill.
intentnav_candidate ToCandidate(const candidates::Candidate& c);

}  // namespace intentnav::capi

// Returns from an entry point with the C status of a failed core call, recorded as the
// handle's last error.
#define INTENTNAV_RECORD_IF_ERROR(handle, expr)                                       \
  do {                                                                                \
    if (const ::intentnav::Status s_ = (expr); !s_.ok()) return Record((handle), s_); \
  } while (0)

#define INTENTNAV_CAPI_BEGIN try {
#define INTENTNAV_CAPI_END(handle)                                                     \
  }                                                                                    \
  catch (const std::bad_alloc&) {                                                      \
    return Fail(handle, StatusCode::kOutOfMemory, "out of memory");                    \
  }                                                                                    \
  catch (const std::exception& e) {                                                    \
    return Fail(handle, StatusCode::kInternal, std::string("exception: ") + e.what()); \
  }                                                                                    \
  catch (...) {                                                                        \
    return Fail(handle, StatusCode::kInternal, "unknown exception");                   \
  }

#define INTENTNAV_REQUIRE_HANDLE(h) \
  if ((h) == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "navigator is NULL")
