// The C API's diagnostics: the selector's health counters (answered, failed, invalid,
// timed out, replaced by the fallback) and the per-module latency statistics.
#include <cstddef>
#include <cstdint>
#include <string>

#include "capi_internal.h"
#include "intentnav/intentnav.h"
#include "intentnav/runtime/navigator.h"
#include "output_buffer.h"

using intentnav::Status;
using intentnav::StatusCode;
using namespace intentnav::capi;

namespace {

namespace rt = intentnav::runtime;

// Module values are the same on both sides of the boundary, and every module has one.
static_assert(static_cast<int>(rt::LatencyModule::kMapUpdate) == INTENTNAV_LATENCY_MAP_UPDATE,
              "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kFrontiers) == INTENTNAV_LATENCY_FRONTIERS,
              "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kRender) == INTENTNAV_LATENCY_RENDER, "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kSelection) == INTENTNAV_LATENCY_SELECTION,
              "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kCycle) == INTENTNAV_LATENCY_CYCLE, "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kSelectorEncode) ==
                  INTENTNAV_LATENCY_SELECTOR_ENCODE,
              "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kSelectorTransport) ==
                  INTENTNAV_LATENCY_SELECTOR_TRANSPORT,
              "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kSelectorParse) ==
                  INTENTNAV_LATENCY_SELECTOR_PARSE,
              "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kCount) == INTENTNAV_LATENCY_SELECTOR_PARSE + 1,
              "every latency module has a C value");

}  // namespace

extern "C" {

intentnav_status intentnav_navigator_get_selector_stats(const intentnav_navigator* navigator,
                                                        intentnav_selector_stats* stats) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (stats == nullptr) return Fail(navigator, StatusCode::kNullArgument, "stats is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator,
      CheckStructSize(stats, offsetof(intentnav_selector_stats, hung_workers) + sizeof(uint64_t),
                      "intentnav_selector_stats"));
  const intentnav::runtime::SelectorStats st = navigator->nav->selector_stats();
  intentnav_selector_stats v{};
  v.requests = st.requests;
  v.answered = st.answered;
  v.errors = st.errors;
  v.invalid = st.invalid;
  v.timeouts = st.timeouts;
  v.fallbacks = st.fallbacks;
  v.stale = st.stale;
  v.late_answers = st.late_answers;
  v.hung_workers = st.hung_workers;
  CopyOut(stats, v);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_latency(const intentnav_navigator* navigator,
                                                 int32_t module, intentnav_latency* latency) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (latency == nullptr) return Fail(navigator, StatusCode::kNullArgument, "latency is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator, CheckStructSize(latency, offsetof(intentnav_latency, max_ms) + sizeof(double),
                                 "intentnav_latency"));
  if (module < INTENTNAV_LATENCY_MAP_UPDATE || module > INTENTNAV_LATENCY_SELECTOR_PARSE) {
    return Fail(
        navigator, StatusCode::kInvalidArgument,
        "latency module " + std::to_string(module) + " is not MAP_UPDATE..SELECTOR_PARSE (0..7)");
  }
  const intentnav::runtime::LatencyReport report = navigator->nav->Latency();
  const intentnav::runtime::LatencySummary& m =
      report[static_cast<intentnav::runtime::LatencyModule>(module)];
  intentnav_latency v{};
  v.count = m.count;
  v.mean_ms = m.mean_ms;
  v.std_ms = m.std_ms;
  v.median_ms = m.median_ms;
  v.max_ms = m.max_ms;
  CopyOut(latency, v);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_reset_latency(intentnav_navigator* navigator) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  navigator->nav->ResetLatency();
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

}  // extern "C"
