// The C API: argument checks, struct conversion and the exception firewall. Every entry
// point is wrapped in INTENTNAV_CAPI_BEGIN / INTENTNAV_CAPI_END so no C++ exception crosses
// the boundary; failures are recorded as the handle's (or this thread's) last error.
#include "intentnav/intentnav.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include "capi_internal.h"
#include "input_extent.h"
#include "intentnav/config/echo.h"
#include "intentnav/config/yaml_config.h"
#include "intentnav/core/log.h"
#include "intentnav/core/status.h"
#include "intentnav/render/bev_renderer.h"
#include "intentnav/runtime/navigator.h"
#include "intentnav/runtime/waypoint_follower.h"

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

namespace {

bool Finite(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

// Unit quaternion (w, x, y, z) + position -> pose. Norm must be within 1e-3 of 1.
Status ToPose(const double position[3], const double q[4], const char* what,
              intentnav::Pose3* out) {
  if (!Finite(position, 3) || !Finite(q, 4)) {
    return Status(StatusCode::kNonFinite, std::string(what) + " contains NaN or inf");
  }
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::fabs(norm - 1.0) > 1e-3) {
    return Status(StatusCode::kInvalidArgument, std::string(what) +
                                                    " orientation is not a unit quaternion (norm " +
                                                    std::to_string(norm) + ")");
  }
  const Eigen::Quaterniond quat(q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm);
  *out = intentnav::Pose3::Identity();
  out->linear() = quat.toRotationMatrix();
  out->translation() = Eigen::Vector3d(position[0], position[1], position[2]);
  return Status::Ok();
}

Status CheckWindow(int32_t window) {
  if (window != INTENTNAV_WINDOW_LOCAL && window != INTENTNAV_WINDOW_GLOBAL) {
    return Status(StatusCode::kInvalidArgument,
                  "window " + std::to_string(window) + " is not LOCAL (0) or GLOBAL (1)");
  }
  return Status::Ok();
}

intentnav_status CreateFromOptions(const intentnav::runtime::NavigatorOptions& options,
                                   intentnav_navigator** out) {
  auto handle = std::make_unique<intentnav_navigator>();
  const Status s = intentnav::runtime::Navigator::Create(options, &handle->nav);
  if (!s.ok()) return Record(nullptr, s);
  *out = handle.release();
  return INTENTNAV_OK;
}

}  // namespace

// ------------------------------------------------------------------ decision loop helpers
namespace {

namespace rt = intentnav::runtime;

// Enum values are the same on both sides of the boundary.
static_assert(static_cast<int>(StatusCode::kUnknownCategory) == INTENTNAV_ERROR_UNKNOWN_CATEGORY,
              "pinned");
static_assert(static_cast<int>(StatusCode::kTimeout) == INTENTNAV_ERROR_TIMEOUT, "pinned");
static_assert(static_cast<int>(StatusCode::kSelectorFailed) == INTENTNAV_ERROR_SELECTOR_FAILED,
              "pinned");
static_assert(static_cast<int>(rt::NavState::kIdle) == INTENTNAV_STATE_IDLE, "pinned");
static_assert(static_cast<int>(rt::NavState::kSweeping) == INTENTNAV_STATE_SWEEPING, "pinned");
static_assert(static_cast<int>(rt::NavState::kDeciding) == INTENTNAV_STATE_DECIDING, "pinned");
static_assert(static_cast<int>(rt::NavState::kNavigating) == INTENTNAV_STATE_NAVIGATING, "pinned");
static_assert(static_cast<int>(rt::NavState::kStop) == INTENTNAV_STATE_STOP, "pinned");
static_assert(static_cast<int>(rt::NavState::kExhausted) == INTENTNAV_STATE_EXHAUSTED, "pinned");
static_assert(static_cast<int>(rt::Trigger::kNone) == INTENTNAV_TRIGGER_NONE, "pinned");
static_assert(static_cast<int>(rt::Trigger::kFirst) == INTENTNAV_TRIGGER_FIRST, "pinned");
static_assert(static_cast<int>(rt::Trigger::kReachedWaypoint) == INTENTNAV_TRIGGER_REACHED_WAYPOINT,
              "pinned");
static_assert(static_cast<int>(rt::Trigger::kPeriodic) == INTENTNAV_TRIGGER_PERIODIC, "pinned");
static_assert(static_cast<int>(rt::Trigger::kNewTarget) == INTENTNAV_TRIGGER_NEW_TARGET, "pinned");
static_assert(static_cast<int>(rt::Trigger::kRequested) == INTENTNAV_TRIGGER_REQUESTED, "pinned");
static_assert(static_cast<int>(rt::PixelEncoding::kRgb8) == INTENTNAV_PIXEL_RGB8, "pinned");
static_assert(static_cast<int>(rt::PixelEncoding::kBgr8) == INTENTNAV_PIXEL_BGR8, "pinned");
static_assert(static_cast<int>(rt::WaypointEventKind::kNewWaypoint) == INTENTNAV_EVENT_NEW_WAYPOINT,
              "pinned");
static_assert(static_cast<int>(rt::WaypointEventKind::kTargetAccepted) ==
                  INTENTNAV_EVENT_TARGET_ACCEPTED,
              "pinned");
static_assert(static_cast<int>(rt::WaypointEventKind::kTargetLost) == INTENTNAV_EVENT_TARGET_LOST,
              "pinned");
static_assert(static_cast<int>(rt::WaypointEventKind::kStop) == INTENTNAV_EVENT_STOP, "pinned");
static_assert(static_cast<int>(rt::WaypointEventKind::kExhausted) == INTENTNAV_EVENT_EXHAUSTED,
              "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kMapUpdate) == INTENTNAV_LATENCY_MAP_UPDATE,
              "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kFrontiers) == INTENTNAV_LATENCY_FRONTIERS,
              "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kRender) == INTENTNAV_LATENCY_RENDER, "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kSelection) == INTENTNAV_LATENCY_SELECTION,
              "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kCycle) == INTENTNAV_LATENCY_CYCLE, "pinned");
static_assert(static_cast<int>(rt::LatencyModule::kCount) == INTENTNAV_LATENCY_CYCLE + 1,
              "every latency module has a C value");
static_assert(static_cast<int>(intentnav::planning::DiscreteAction::kStop) ==
                      INTENTNAV_ACTION_STOP &&
                  static_cast<int>(intentnav::planning::DiscreteAction::kMoveForward) ==
                      INTENTNAV_ACTION_MOVE_FORWARD &&
                  static_cast<int>(intentnav::planning::DiscreteAction::kTurnLeft) ==
                      INTENTNAV_ACTION_TURN_LEFT &&
                  static_cast<int>(intentnav::planning::DiscreteAction::kTurnRight) ==
                      INTENTNAV_ACTION_TURN_RIGHT,
              "pinned");
static_assert(static_cast<int>(rt::FollowOutcome::kMoving) == INTENTNAV_FOLLOW_MOVING &&
                  static_cast<int>(rt::FollowOutcome::kTurning) == INTENTNAV_FOLLOW_TURNING &&
                  static_cast<int>(rt::FollowOutcome::kStopped) == INTENTNAV_FOLLOW_STOPPED &&
                  static_cast<int>(rt::FollowOutcome::kUnreachable) == INTENTNAV_FOLLOW_UNREACHABLE,
              "pinned");

constexpr std::size_t kMaxDetections = 1024;
constexpr int64_t kMaxBoxPixels = int64_t{1} << 26;

// Copies a library-side value into a caller struct of `dst->struct_size` bytes (<= ours).
template <typename T>
void CopyOut(T* dst, T value) {
  value.struct_size = dst->struct_size;
  std::memcpy(dst, &value, std::min<std::size_t>(dst->struct_size, sizeof(T)));
}

intentnav_candidate ToCandidate(const intentnav::candidates::Candidate& c) {
  intentnav_candidate v{};
  v.struct_size = sizeof(v);
  v.id = c.id;
  v.type = c.type == intentnav::policy::CandidateType::kTarget ? INTENTNAV_CANDIDATE_TARGET
                                                               : INTENTNAV_CANDIDATE_FRONTIER;
  v.inside_crop = c.inside_crop ? 1 : 0;
  v.x = c.world.x();
  v.y = c.world.y();
  v.row = c.cell.row;
  v.col = c.cell.col;
  v.pixel_row = c.pixel.row;
  v.pixel_col = c.pixel.col;
  for (int k = 0; k < 3; ++k) v.feature[k] = c.feature[static_cast<std::size_t>(k)];
  v.geodesic = c.geodesic;
  v.frontier_size = c.frontier_size;
  v.trajectory_distance = c.trajectory_distance;
  return v;
}

// A library image as the RGB8 view a callback sees (data stays owned by `rgb`).
intentnav_image_view ToView(const cv::Mat& rgb) {
  intentnav_image_view v{};
  if (rgb.empty() || rgb.type() != CV_8UC3) return v;
  v.data = rgb.data;
  v.width = rgb.cols;
  v.height = rgb.rows;
  v.stride_bytes = rgb.step[0];
  return v;
}

// Copies an RGB8 Mat into a tightly packed caller buffer, with the size-query convention:
// rgb NULL and capacity 0 only report the size.
intentnav_status CopyImage(const intentnav_navigator* handle, const cv::Mat& image,
                           const char* what, uint8_t* rgb, std::size_t capacity, int32_t* width,
                           int32_t* height) {
  if (image.empty() || image.type() != CV_8UC3) {
    return Fail(handle, StatusCode::kInternal, std::string(what) + " is not an 8-bit RGB image");
  }
  *width = image.cols;
  *height = image.rows;
  if (rgb == nullptr) return INTENTNAV_OK;
  const std::size_t row = static_cast<std::size_t>(image.cols) * 3;
  const std::size_t need = row * static_cast<std::size_t>(image.rows);
  if (capacity < need) {
    return Fail(handle, StatusCode::kBufferTooSmall,
                "capacity " + std::to_string(capacity) + " bytes is below the " +
                    std::to_string(need) + " of the " + std::to_string(image.cols) + " x " +
                    std::to_string(image.rows) + " RGB " + what);
  }
  for (int r = 0; r < image.rows; ++r) std::memcpy(rgb + r * row, image.ptr<uint8_t>(r), row);
  return INTENTNAV_OK;
}

// Output-buffer arguments shared by the image getters.
intentnav_status CheckImageArgs(const intentnav_navigator* handle, const uint8_t* rgb,
                                std::size_t capacity, const int32_t* width, const int32_t* height) {
  if (width == nullptr || height == nullptr) {
    return Fail(handle, StatusCode::kNullArgument, "width or height is NULL");
  }
  if (rgb == nullptr && capacity > 0) {
    return Fail(handle, StatusCode::kNullArgument, "rgb is NULL with a non-zero capacity");
  }
  return INTENTNAV_OK;
}

// The C selector plug-in behind the policy::Selector interface. Runs on the worker thread.
class CSelector final : public intentnav::policy::Selector {
 public:
  CSelector(const intentnav_selector_plugin& plugin, const rt::Navigator* navigator)
      // The name reaches every selector message: cut and escaped like any echoed input.
      : name_(plugin.name
                  ? intentnav::config::Printable(plugin.name, intentnav::config::kMaxEchoBytes)
                  : "c_plugin"),
        select_(plugin.select),
        user_data_(plugin.user_data),
        wants_images_(plugin.wants_images != 0),
        navigator_(navigator) {}

  const char* name() const override { return name_.c_str(); }
  bool wants_images() const override { return wants_images_; }

  Status Select(const intentnav::policy::SelectorInput& in,
                std::vector<double>* probabilities) override {
    INTENTNAV_RETURN_IF_ERROR(intentnav::policy::ValidateSelectorInput(in));
    const std::size_t n = in.candidates.size();
    // The selector input carries type, position, feature and geodesic; the cell, crop pixel
    // and frontier size come from the decision record, which the navigator publishes before
    // handing the selection to this thread (and which no other decision replaces meanwhile).
    rt::DecisionRecord record;
    const bool has_record = navigator_->LastDecision(&record).ok() &&
                            record.candidates.size() == n && Matches(record, in);
    std::vector<intentnav_candidate> cands(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (has_record) {
        cands[i] = ToCandidate(record.candidates[i]);
      } else {
        const intentnav::policy::SelectorCandidate& c = in.candidates[i];
        intentnav_candidate v{};
        v.struct_size = sizeof(v);
        v.id = static_cast<int32_t>(i);
        v.type = c.type == intentnav::policy::CandidateType::kTarget ? INTENTNAV_CANDIDATE_TARGET
                                                                     : INTENTNAV_CANDIDATE_FRONTIER;
        v.x = c.world.x();
        v.y = c.world.y();
        v.pixel_row = v.pixel_col = std::numeric_limits<double>::quiet_NaN();
        for (int k = 0; k < 3; ++k) v.feature[k] = c.feature[static_cast<std::size_t>(k)];
        v.geodesic = c.geodesic;
        cands[i] = v;
      }
      cands[i].followed = in.candidates[i].followed ? 1 : 0;
      cands[i].trajectory_distance = in.candidates[i].trajectory_distance;
    }
    std::vector<intentnav_image_view> images;
    if (wants_images_) {
      images.resize(n);
      for (std::size_t i = 0; i < n && i < in.images.size(); ++i) images[i] = ToView(in.images[i]);
    }
    intentnav_selector_request req{};
    req.struct_size = sizeof(req);
    req.goal = in.goal.c_str();
    req.agent_x = in.agent.x();
    req.agent_y = in.agent.y();
    req.agent_yaw = in.agent_yaw;
    req.candidate_count = n;
    req.candidates = cands.data();
    req.candidate_stride = sizeof(intentnav_candidate);
    req.prompt = in.prompt.c_str();
    req.prompt_length = in.prompt.size();
    req.bev = ToView(in.bev);
    req.images = wants_images_ ? images.data() : nullptr;

    std::vector<double> p(n, 0.0);
    const intentnav_status st = select_(&req, p.data(), user_data_);
    if (st != INTENTNAV_OK) {
      return Status(StatusCode::kSelectorFailed, "plug-in '" + name_ + "' returned " +
                                                     std::to_string(static_cast<int>(st)) + " (" +
                                                     intentnav_status_name(st) + ")");
    }
    // Non-finite, negative or non-normalised answers go back as they are: the navigator
    // checks every selector's answer and counts them in selector_stats.invalid (an error
    // status here would count them as errors).
    *probabilities = std::move(p);
    return Status::Ok();
  }

 private:
  static bool Matches(const rt::DecisionRecord& record,
                      const intentnav::policy::SelectorInput& in) {
    for (std::size_t i = 0; i < in.candidates.size(); ++i) {
      if (record.candidates[i].world != in.candidates[i].world ||
          record.candidates[i].type != in.candidates[i].type) {
        return false;
      }
    }
    return true;
  }

  std::string name_;
  intentnav_select_fn select_;
  void* user_data_;
  bool wants_images_;
  const rt::Navigator* navigator_;
};

}  // namespace

namespace intentnav::capi {

// A caller's update result back to the C++ form (for the follower).
Status FromUpdateResult(const intentnav_update_result& u, intentnav::runtime::UpdateResult* out) {
  if (u.state < INTENTNAV_STATE_IDLE || u.state > INTENTNAV_STATE_EXHAUSTED) {
    return Status(StatusCode::kInvalidArgument,
                  "update state " + std::to_string(u.state) + " is not IDLE..EXHAUSTED (0..5)");
  }
  if (u.trigger < INTENTNAV_TRIGGER_NONE || u.trigger > INTENTNAV_TRIGGER_REQUESTED) {
    return Status(StatusCode::kInvalidArgument,
                  "update trigger " + std::to_string(u.trigger) + " is not NONE..REQUESTED (0..5)");
  }
  if (u.has_waypoint && (!std::isfinite(u.waypoint_x) || !std::isfinite(u.waypoint_y))) {
    return Status(StatusCode::kNonFinite, "update waypoint contains NaN or inf");
  }
  intentnav::runtime::UpdateResult r;
  r.state = static_cast<intentnav::runtime::NavState>(u.state);
  r.has_waypoint = u.has_waypoint != 0;
  r.waypoint.position = Eigen::Vector2d(u.waypoint_x, u.waypoint_y);
  r.waypoint.is_target = u.is_target != 0;
  r.decision = u.decision;
  r.new_decision = u.new_decision != 0;
  r.trigger = static_cast<intentnav::runtime::Trigger>(u.trigger);
  r.candidates = u.candidate_count;
  *out = r;
  return Status::Ok();
}

}  // namespace intentnav::capi

namespace {

Status ToFollowerOptions(const intentnav_follower_options& o, rt::WaypointFollowerOptions* out) {
  const double reals[] = {o.lookahead,     o.turn_angle,   o.goal_tolerance, o.max_speed,
                          o.max_turn_rate, o.heading_gain, o.stuck_distance, o.sweep_turn_rate};
  if (!Finite(reals, 8)) {
    return Status(StatusCode::kNonFinite, "intentnav_follower_options contains NaN or inf");
  }
  const auto positive = [](double v, const char* name) {
    return v > 0.0 ? Status::Ok()
                   : Status(StatusCode::kInvalidArgument,
                            std::string("follower option ") + name + " must be > 0");
  };
  INTENTNAV_RETURN_IF_ERROR(positive(o.lookahead, "lookahead"));
  INTENTNAV_RETURN_IF_ERROR(positive(o.goal_tolerance, "goal_tolerance"));
  INTENTNAV_RETURN_IF_ERROR(positive(o.max_speed, "max_speed"));
  INTENTNAV_RETURN_IF_ERROR(positive(o.max_turn_rate, "max_turn_rate"));
  INTENTNAV_RETURN_IF_ERROR(positive(o.heading_gain, "heading_gain"));
  INTENTNAV_RETURN_IF_ERROR(positive(o.sweep_turn_rate, "sweep_turn_rate"));
  if (!(o.turn_angle > 0.0 && o.turn_angle <= M_PI)) {
    return Status(StatusCode::kInvalidArgument, "follower option turn_angle must be in (0, pi]");
  }
  if (o.stuck_distance < 0.0) {
    return Status(StatusCode::kInvalidArgument, "follower option stuck_distance must be >= 0");
  }
  if (o.stuck_steps < 1 || o.replan_period < 1 || o.max_failed_plans < 1) {
    return Status(StatusCode::kInvalidArgument,
                  "follower options stuck_steps, replan_period and max_failed_plans must be >= 1");
  }
  rt::WaypointFollowerOptions w;
  w.follower.lookahead = o.lookahead;
  w.follower.turn_angle = o.turn_angle;
  w.follower.goal_tolerance = o.goal_tolerance;
  w.follower.max_speed = o.max_speed;
  w.follower.max_turn_rate = o.max_turn_rate;
  w.follower.heading_gain = o.heading_gain;
  w.follower.stuck_steps = o.stuck_steps;
  w.follower.stuck_distance = o.stuck_distance;
  w.replan_period = o.replan_period;
  w.max_failed_plans = o.max_failed_plans;
  w.sweep_turn_rate = o.sweep_turn_rate;
  *out = w;
  return Status::Ok();
}

}  // namespace

struct intentnav_follower {
  intentnav_navigator* handle = nullptr;  // errors are recorded here
  mutable std::mutex mutex;               // serialises calls on this follower
  std::unique_ptr<intentnav::runtime::WaypointFollower> follower;
};

namespace {

// Arguments shared by next_action and next_velocity.
intentnav_status FollowerInput(intentnav_follower* follower, const intentnav_update_result* update,
                               double x, double y, double yaw,
                               intentnav::runtime::UpdateResult* u) {
  if (update == nullptr) return Fail(follower->handle, StatusCode::kNullArgument, "update is NULL");
  if (const Status s = CheckStructSize(
          update, offsetof(intentnav_update_result, candidate_count) + sizeof(int32_t),
          "intentnav_update_result");
      !s.ok()) {
    return Record(follower->handle, s);
  }
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw)) {
    return Fail(follower->handle, StatusCode::kNonFinite, "agent x, y or yaw is not finite");
  }
  return Record(follower->handle, FromUpdateResult(*update, u));
}

}  // namespace

#define INTENTNAV_REQUIRE_FOLLOWER(f) \
  if ((f) == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "follower is NULL")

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

intentnav_status intentnav_navigator_create(const char* yaml_text, uint32_t api_version,
                                            intentnav_navigator** out) {
  INTENTNAV_CAPI_BEGIN
  if (out == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "out is NULL");
  *out = nullptr;
  INTENTNAV_RECORD_IF_ERROR(nullptr, CheckVersion(api_version));
  intentnav::runtime::NavigatorOptions options;
  if (yaml_text != nullptr) {
    INTENTNAV_RECORD_IF_ERROR(nullptr,
                              intentnav::config::ParseNavigatorOptions(yaml_text, &options));
  }
  return CreateFromOptions(options, out);
  INTENTNAV_CAPI_END(nullptr)
}

intentnav_status intentnav_navigator_create_from_file(const char* path, uint32_t api_version,
                                                      intentnav_navigator** out) {
  INTENTNAV_CAPI_BEGIN
  if (out == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "out is NULL");
  *out = nullptr;
  if (path == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "path is NULL");
  INTENTNAV_RECORD_IF_ERROR(nullptr, CheckVersion(api_version));
  intentnav::runtime::NavigatorOptions options;
  INTENTNAV_RECORD_IF_ERROR(nullptr, intentnav::config::LoadNavigatorOptionsFile(path, &options));
  return CreateFromOptions(options, out);
  INTENTNAV_CAPI_END(nullptr)
}

void intentnav_navigator_destroy(intentnav_navigator* navigator) {
  try {
    delete navigator;
  } catch (...) {
    // Destructors do not throw; the firewall stays anyway.
  }
}

intentnav_status intentnav_navigator_push_pose(intentnav_navigator* navigator,
                                               const intentnav_pose* pose) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (pose == nullptr) return Fail(navigator, StatusCode::kNullArgument, "pose is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator, CheckStructSize(pose, offsetof(intentnav_pose, orientation) + 4 * sizeof(double),
                                 "intentnav_pose"));
  intentnav::Pose3 body;
  INTENTNAV_RECORD_IF_ERROR(navigator, ToPose(pose->position, pose->orientation, "pose", &body));
  return Record(navigator, navigator->nav->PushPose(pose->stamp, body));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_push_depth(intentnav_navigator* navigator,
                                                const intentnav_depth_frame* frame) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (frame == nullptr) return Fail(navigator, StatusCode::kNullArgument, "depth frame is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator,
      CheckStructSize(frame,
                      offsetof(intentnav_depth_frame, camera_orientation) + 4 * sizeof(double),
                      "intentnav_depth_frame"));
  intentnav::runtime::DepthFrame f;
  f.stamp = frame->stamp;
  f.image.data = frame->data;
  f.image.width = frame->width;
  f.image.height = frame->height;
  f.image.stride_bytes = frame->stride_bytes;
  if (frame->encoding != INTENTNAV_DEPTH_FLOAT32_M &&
      frame->encoding != INTENTNAV_DEPTH_UINT16_MM) {
    return Fail(navigator, StatusCode::kUnsupportedEncoding,
                "depth encoding " + std::to_string(frame->encoding) +
                    " is not FLOAT32_M (0) or UINT16_MM (1)");
  }
  f.image.encoding = static_cast<intentnav::map::DepthEncoding>(frame->encoding);
  const std::size_t data_size =
      HasField(frame->struct_size, offsetof(intentnav_depth_frame, data_size) + sizeof(size_t))
          ? frame->data_size
          : 0;
  INTENTNAV_RECORD_IF_ERROR(
      navigator, CheckImageExtent("depth", frame->width, frame->height, frame->stride_bytes,
                                  frame->encoding == INTENTNAV_DEPTH_FLOAT32_M ? 4 : 2, data_size));
  f.intrinsics = {frame->fx, frame->fy, frame->cx, frame->cy};
  if (frame->has_camera_pose) {
    f.has_camera_pose = true;
    INTENTNAV_RECORD_IF_ERROR(navigator, ToPose(frame->camera_position, frame->camera_orientation,
                                                "camera pose", &f.camera_pose));
  }
  return Record(navigator, navigator->nav->PushDepth(f));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_push_lidar(intentnav_navigator* navigator,
                                                const intentnav_lidar_scan* scan) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (scan == nullptr) return Fail(navigator, StatusCode::kNullArgument, "LiDAR scan is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator, CheckStructSize(scan, offsetof(intentnav_lidar_scan, frame) + sizeof(int32_t),
                                 "intentnav_lidar_scan"));
  if (scan->frame != INTENTNAV_POINTS_SENSOR && scan->frame != INTENTNAV_POINTS_WORLD) {
    return Fail(navigator, StatusCode::kInvalidArgument,
                "LiDAR frame " + std::to_string(scan->frame) + " is not SENSOR (0) or WORLD (1)");
  }
  const std::size_t data_size =
      HasField(scan->struct_size, offsetof(intentnav_lidar_scan, data_size) + sizeof(size_t))
          ? scan->data_size
          : 0;
  INTENTNAV_RECORD_IF_ERROR(navigator,
                            CheckPointExtent(scan->count, scan->stride_floats, data_size));
  intentnav::runtime::LidarFrame f;
  f.stamp = scan->stamp;
  f.scan.points = scan->points;
  f.scan.count = scan->count;
  f.scan.stride_floats = scan->stride_floats == 0 ? 3 : scan->stride_floats;
  f.scan.frame = static_cast<intentnav::map::PointFrame>(scan->frame);
  return Record(navigator, navigator->nav->PushLidar(f));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_window(const intentnav_navigator* navigator,
                                                int32_t window, intentnav_window_info* info) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (info == nullptr) return Fail(navigator, StatusCode::kNullArgument, "info is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator, CheckStructSize(info, offsetof(intentnav_window_info, agent_col) + sizeof(int32_t),
                                 "intentnav_window_info"));
  INTENTNAV_RECORD_IF_ERROR(navigator, CheckWindow(window));
  intentnav::map::CellRect rect;
  INTENTNAV_RECORD_IF_ERROR(
      navigator, navigator->nav->Window(static_cast<intentnav::runtime::MapWindow>(window), &rect));
  const double res = navigator->nav->resolution();
  const intentnav::map::GridGeometry geometry(res);
  intentnav_window_info v{};
  v.struct_size = info->struct_size;
  v.width = rect.cols;
  v.height = rect.rows;
  v.row0 = rect.row0;
  v.col0 = rect.col0;
  v.resolution = res;
  const Eigen::Vector2d corner = geometry.WindowCorner(rect);
  v.origin_x = corner.x();
  v.origin_y = corner.y();
  intentnav::map::CellRect local;
  (void)navigator->nav->Window(intentnav::runtime::MapWindow::kLocal, &local);
  // The local window is centred on the agent cell.
  v.agent_row = local.row0 + local.rows / 2 - rect.row0;
  v.agent_col = local.col0 + local.cols / 2 - rect.col0;
  std::memcpy(info, &v, std::min<std::size_t>(info->struct_size, sizeof(v)));
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_read_layer(const intentnav_navigator* navigator,
                                                int32_t window, int32_t layer, uint8_t* buffer,
                                                size_t buffer_size, size_t stride) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (buffer == nullptr) return Fail(navigator, StatusCode::kNullArgument, "buffer is NULL");
  INTENTNAV_RECORD_IF_ERROR(navigator, CheckWindow(window));
  if (layer < INTENTNAV_LAYER_OCCUPANCY || layer > INTENTNAV_LAYER_TRAJECTORY) {
    return Fail(navigator, StatusCode::kInvalidArgument,
                "layer " + std::to_string(layer) + " is not OCCUPANCY..TRAJECTORY (0..3)");
  }
  const auto w = static_cast<intentnav::runtime::MapWindow>(window);
  intentnav::map::CellRect rect;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->Window(w, &rect));
  const std::size_t row_bytes = stride == 0 ? static_cast<std::size_t>(rect.cols) : stride;
  if (row_bytes < static_cast<std::size_t>(rect.cols)) {
    return Fail(navigator, StatusCode::kBufferTooSmall,
                "stride " + std::to_string(stride) + " is below the window width " +
                    std::to_string(rect.cols));
  }
  // stride * (height - 1) + width must not wrap around, or a huge stride passes the check.
  const std::size_t rows_before_last = static_cast<std::size_t>(rect.rows - 1);
  if (rows_before_last > 0 &&
      row_bytes > (std::numeric_limits<std::size_t>::max() - static_cast<std::size_t>(rect.cols)) /
                      rows_before_last) {
    return Fail(navigator, StatusCode::kBufferTooSmall,
                "stride " + std::to_string(stride) + " makes the window larger than memory");
  }
  const std::size_t need = row_bytes * (rect.rows - 1) + rect.cols;
  if (buffer_size < need) {
    return Fail(navigator, StatusCode::kBufferTooSmall,
                "buffer of " + std::to_string(buffer_size) + " bytes is below the " +
                    std::to_string(need) + " the window needs");
  }
  return Record(navigator, navigator->nav->ReadLayer(w, static_cast<intentnav::map::Layer>(layer),
                                                     buffer, row_bytes));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_update_frontiers(intentnav_navigator* navigator,
                                                      size_t* count) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  std::vector<intentnav::frontier::Frontier> found;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->ExtractFrontiers(&found));
  std::lock_guard<std::mutex> lock(navigator->mutex);
  navigator->frontiers.swap(found);
  if (count) *count = navigator->frontiers.size();
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_frontiers(const intentnav_navigator* navigator,
                                                   intentnav_frontier* out, size_t capacity,
                                                   size_t* count) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (count == nullptr) return Fail(navigator, StatusCode::kNullArgument, "count is NULL");
  if (out == nullptr && capacity > 0) {
    return Fail(navigator, StatusCode::kNullArgument, "out is NULL with a non-zero capacity");
  }
  std::vector<intentnav_frontier> snapshot;
  {
    std::lock_guard<std::mutex> lock(navigator->mutex);
    for (const auto& f : navigator->frontiers) {
      intentnav_frontier v{};
      v.x = f.position.x();
      v.y = f.position.y();
      v.row = f.cell.row;
      v.col = f.cell.col;
      v.size_cells = f.size;
      snapshot.push_back(v);
    }
  }
  *count = snapshot.size();
  if (out == nullptr) return INTENTNAV_OK;
  const std::size_t element = out[0].struct_size;
  INTENTNAV_RECORD_IF_ERROR(
      navigator, CheckStructSize(out, offsetof(intentnav_frontier, size_cells) + sizeof(uint32_t),
                                 "intentnav_frontier"));
  if (capacity < snapshot.size()) {
    return Fail(navigator, StatusCode::kBufferTooSmall,
                "capacity " + std::to_string(capacity) + " is below the " +
                    std::to_string(snapshot.size()) + " frontiers");
  }
  // Elements are laid out with the caller's struct size, so older callers keep working.
  auto* bytes = reinterpret_cast<unsigned char*>(out);
  for (std::size_t i = 0; i < snapshot.size(); ++i) {
    snapshot[i].struct_size = static_cast<uint32_t>(element);
    std::memcpy(bytes + i * element, &snapshot[i], std::min(element, sizeof(intentnav_frontier)));
  }
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_frontier_cells(const intentnav_navigator* navigator,
                                                        size_t index, int32_t* rowcol,
                                                        size_t capacity_cells, size_t* count) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (count == nullptr) return Fail(navigator, StatusCode::kNullArgument, "count is NULL");
  if (rowcol == nullptr && capacity_cells > 0) {
    return Fail(navigator, StatusCode::kNullArgument, "rowcol is NULL with a non-zero capacity");
  }
  std::vector<intentnav::map::CellIndex> cells;
  std::size_t frontier_count = 0;
  {
    std::lock_guard<std::mutex> lock(navigator->mutex);
    frontier_count = navigator->frontiers.size();
    if (index < frontier_count) cells = navigator->frontiers[index].cells;
  }
  if (index >= frontier_count) {
    return Fail(navigator, StatusCode::kIndexOutOfRange,
                "frontier index " + std::to_string(index) + " is not below " +
                    std::to_string(frontier_count));
  }
  *count = cells.size();
  if (rowcol == nullptr) return INTENTNAV_OK;
  if (capacity_cells < cells.size()) {
    return Fail(navigator, StatusCode::kBufferTooSmall,
                "capacity " + std::to_string(capacity_cells) + " is below the " +
                    std::to_string(cells.size()) + " cells");
  }
  for (std::size_t i = 0; i < cells.size(); ++i) {
    rowcol[2 * i] = cells[i].row;
    rowcol[2 * i + 1] = cells[i].col;
  }
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_map_stats(const intentnav_navigator* navigator,
                                                   intentnav_map_stats* stats) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (stats == nullptr) return Fail(navigator, StatusCode::kNullArgument, "stats is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator,
      CheckStructSize(stats, offsetof(intentnav_map_stats, memory_bytes) + sizeof(uint64_t),
                      "intentnav_map_stats"));
  intentnav_map_stats v{};
  v.struct_size = stats->struct_size;
  v.memory_bytes = navigator->nav->map_memory_bytes();
  v.tiles = v.memory_bytes / sizeof(intentnav::map::TiledGrid::Tile);
  std::memcpy(stats, &v, std::min<std::size_t>(stats->struct_size, sizeof(v)));
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

// ------------------------------------------------------------------ RGB and detections

intentnav_status intentnav_navigator_push_rgb(intentnav_navigator* navigator,
                                              const intentnav_rgb_frame* frame) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (frame == nullptr) return Fail(navigator, StatusCode::kNullArgument, "RGB frame is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator, CheckStructSize(frame, offsetof(intentnav_rgb_frame, cy) + sizeof(double),
                                 "intentnav_rgb_frame"));
  if (frame->data == nullptr) return Fail(navigator, StatusCode::kNullArgument, "RGB data is NULL");
  if (frame->encoding != INTENTNAV_PIXEL_RGB8 && frame->encoding != INTENTNAV_PIXEL_BGR8) {
    return Fail(navigator, StatusCode::kUnsupportedEncoding,
                "RGB encoding " + std::to_string(frame->encoding) + " is not RGB8 (0) or BGR8 (1)");
  }
  const double k[4] = {frame->fx, frame->fy, frame->cx, frame->cy};
  if (!std::isfinite(frame->stamp) || !Finite(k, 4)) {
    return Fail(navigator, StatusCode::kNonFinite, "RGB stamp or intrinsics contain NaN or inf");
  }
  const bool no_intrinsics = k[0] == 0.0 && k[1] == 0.0 && k[2] == 0.0 && k[3] == 0.0;
  if (!no_intrinsics && !(k[0] > 0.0 && k[1] > 0.0)) {
    return Fail(navigator, StatusCode::kInvalidArgument,
                "RGB intrinsics need fx > 0 and fy > 0 (or all zero for the default)");
  }
  const std::size_t data_size =
      HasField(frame->struct_size, offsetof(intentnav_rgb_frame, data_size) + sizeof(size_t))
          ? frame->data_size
          : 0;
  INTENTNAV_RECORD_IF_ERROR(navigator, CheckImageExtent("RGB", frame->width, frame->height,
                                                        frame->stride_bytes, 3, data_size));
  intentnav::runtime::RgbFrame f;
  f.stamp = frame->stamp;
  f.data = frame->data;
  f.width = frame->width;
  f.height = frame->height;
  f.stride_bytes = frame->stride_bytes;
  f.encoding = static_cast<intentnav::runtime::PixelEncoding>(frame->encoding);
  f.panorama = frame->panorama != 0;
  f.intrinsics = {k[0], k[1], k[2], k[3]};
  return Record(navigator, navigator->nav->PushRgb(f));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_push_detections(intentnav_navigator* navigator, double stamp,
                                                     const intentnav_detection* detections,
                                                     size_t count) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (detections == nullptr && count > 0) {
    return Fail(navigator, StatusCode::kNullArgument, "detections is NULL with a non-zero count");
  }
  if (count > kMaxDetections) {
    return Fail(navigator, StatusCode::kInvalidArgument,
                std::to_string(count) + " detections exceed the 1024 of one frame");
  }
  if (!std::isfinite(stamp)) {
    return Fail(navigator, StatusCode::kNonFinite, "detection stamp is not finite");
  }
  constexpr std::size_t v0_end = offsetof(intentnav_detection, mask) + sizeof(const uint8_t*);
  std::vector<intentnav::target::Detection> dets(count);
  std::size_t element = 0;
  if (count > 0) {
    INTENTNAV_RECORD_IF_ERROR(navigator,
                              CheckStructSize(detections, v0_end, "intentnav_detection"));
    element = detections[0].struct_size;
    if (element % alignof(intentnav_detection) != 0) {
      return Fail(navigator, StatusCode::kStructSize,
                  "intentnav_detection.struct_size " + std::to_string(element) +
                      " is not a multiple of its alignment");
    }
  }
  const auto* bytes = reinterpret_cast<const unsigned char*>(detections);
  for (std::size_t i = 0; i < count; ++i) {
    const auto* d = reinterpret_cast<const intentnav_detection*>(bytes + i * element);
    const std::string which = "detections[" + std::to_string(i) + "]";
    if (d->struct_size != element) {
      return Fail(navigator, StatusCode::kStructSize,
                  which + ".struct_size differs from detections[0].struct_size");
    }
    if (d->label == nullptr) {
      return Fail(navigator, StatusCode::kNullArgument, which + ".label is NULL");
    }
    if (!std::isfinite(d->confidence)) {
      return Fail(navigator, StatusCode::kNonFinite, which + ".confidence is not finite");
    }
    if (d->x1 <= d->x0 || d->y1 <= d->y0) {
      return Fail(navigator, StatusCode::kInvalidArgument,
                  which + " box (" + std::to_string(d->x0) + ", " + std::to_string(d->y0) +
                      ") .. (" + std::to_string(d->x1) + ", " + std::to_string(d->y1) +
                      ") is empty or inverted");
    }
    // Each span is checked before the product: two spans of up to 2^32 - 1 overflow int64
    // (found by fuzz_capi_ingest).
    const int64_t w = static_cast<int64_t>(d->x1) - d->x0;
    const int64_t h = static_cast<int64_t>(d->y1) - d->y0;
    if (w > kMaxBoxPixels || h > kMaxBoxPixels || w * h > kMaxBoxPixels) {
      return Fail(navigator, StatusCode::kInvalidArgument,
                  which + " box is " + std::to_string(w) + " x " + std::to_string(h) +
                      " pixels, above 2^26");
    }
    const int64_t area = w * h;
    intentnav::target::Detection& out = dets[i];
    out.label = d->label;
    out.confidence = d->confidence;
    out.x0 = d->x0;
    out.y0 = d->y0;
    out.x1 = d->x1;
    out.y1 = d->y1;
    if (d->mask != nullptr &&
        HasField(d->struct_size, offsetof(intentnav_detection, mask_size) + sizeof(size_t)) &&
        d->mask_size != 0 && d->mask_size < static_cast<std::size_t>(area)) {
      return Fail(navigator, StatusCode::kBufferTooSmall,
                  which + ".mask_size " + std::to_string(d->mask_size) + " bytes is below the " +
                      std::to_string(area) + " of its box");
    }
    if (d->mask != nullptr) out.mask.assign(d->mask, d->mask + area);
  }
  return Record(navigator, navigator->nav->PushDetections(stamp, dets));
  INTENTNAV_CAPI_END(navigator)
}

// ------------------------------------------------------------------ episode

intentnav_status intentnav_navigator_set_goal(intentnav_navigator* navigator,
                                              const char* category) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (category == nullptr) return Fail(navigator, StatusCode::kNullArgument, "category is NULL");
  return Record(navigator, navigator->nav->SetGoal(category));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_reset(intentnav_navigator* navigator) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->Reset());
  std::lock_guard<std::mutex> lock(navigator->mutex);
  navigator->frontiers.clear();
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_update(intentnav_navigator* navigator, double now,
                                            intentnav_update_result* result) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (result == nullptr) return Fail(navigator, StatusCode::kNullArgument, "result is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator,
      CheckStructSize(result, offsetof(intentnav_update_result, candidate_count) + sizeof(int32_t),
                      "intentnav_update_result"));
  if (!std::isfinite(now)) {
    return Fail(navigator, StatusCode::kNonFinite, "update time is not finite");
  }
  intentnav::runtime::UpdateResult r;
  const Status s = navigator->nav->Update(now, &r);
  if (s.ok() || s.code() == StatusCode::kSelectorFailed) {
    intentnav_update_result v{};
    v.state = static_cast<int32_t>(r.state);
    v.has_waypoint = r.has_waypoint ? 1 : 0;
    v.is_target = r.waypoint.is_target ? 1 : 0;
    v.waypoint_x = r.waypoint.position.x();
    v.waypoint_y = r.waypoint.position.y();
    v.decision = r.decision;
    v.new_decision = r.new_decision ? 1 : 0;
    v.trigger = static_cast<int32_t>(r.trigger);
    v.candidate_count = r.candidates;
    CopyOut(result, v);
  }
  return Record(navigator, s);
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_wait_for_decision(intentnav_navigator* navigator,
                                                       double timeout_s) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (!std::isfinite(timeout_s)) {
    return Fail(navigator, StatusCode::kNonFinite, "timeout is not finite");
  }
  if (timeout_s < 0.0) {
    return Fail(navigator, StatusCode::kInvalidArgument,
                "timeout " + std::to_string(timeout_s) + " s is negative");
  }
  return Record(navigator, navigator->nav->WaitForDecision(timeout_s));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_request_decision(intentnav_navigator* navigator,
                                                      int32_t blacklist_current) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  return Record(navigator, navigator->nav->RequestDecision(blacklist_current != 0));
  INTENTNAV_CAPI_END(navigator)
}

// ------------------------------------------------------------------ last decision

intentnav_status intentnav_navigator_get_decision(const intentnav_navigator* navigator,
                                                  intentnav_decision_info* info) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (info == nullptr) return Fail(navigator, StatusCode::kNullArgument, "info is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator,
      CheckStructSize(info, offsetof(intentnav_decision_info, candidate_count) + sizeof(uint32_t),
                      "intentnav_decision_info"));
  intentnav::runtime::DecisionRecord rec;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->LastDecision(&rec));
  intentnav_decision_info v{};
  v.trigger = static_cast<int32_t>(rec.trigger);
  v.id = rec.id;
  v.stamp = rec.stamp;
  v.chosen = rec.chosen;
  v.candidate_count = static_cast<uint32_t>(rec.candidates.size());
  CopyOut(info, v);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_candidate_count(const intentnav_navigator* navigator,
                                                         size_t* count) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (count == nullptr) return Fail(navigator, StatusCode::kNullArgument, "count is NULL");
  intentnav::runtime::DecisionRecord rec;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->LastDecision(&rec));
  *count = rec.candidates.size();
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_candidate(const intentnav_navigator* navigator,
                                                   size_t index, intentnav_candidate* candidate) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (candidate == nullptr) return Fail(navigator, StatusCode::kNullArgument, "candidate is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator,
      CheckStructSize(candidate, offsetof(intentnav_candidate, probability) + sizeof(double),
                      "intentnav_candidate"));
  intentnav::runtime::DecisionRecord rec;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->LastDecision(&rec));
  if (index >= rec.candidates.size()) {
    return Fail(navigator, StatusCode::kIndexOutOfRange,
                "candidate index " + std::to_string(index) + " is not below " +
                    std::to_string(rec.candidates.size()));
  }
  intentnav_candidate v = ToCandidate(rec.candidates[index]);
  v.chosen = rec.chosen >= 0 && static_cast<std::size_t>(rec.chosen) == index ? 1 : 0;
  v.probability = index < rec.probabilities.size() ? rec.probabilities[index] : 0.0;
  v.followed = rec.followed >= 0 && static_cast<std::size_t>(rec.followed) == index ? 1 : 0;
  CopyOut(candidate, v);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_candidate_image(const intentnav_navigator* navigator,
                                                         size_t index, uint8_t* rgb,
                                                         size_t capacity, int32_t* width,
                                                         int32_t* height) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (const intentnav_status st = CheckImageArgs(navigator, rgb, capacity, width, height);
      st != INTENTNAV_OK) {
    return st;
  }
  intentnav::runtime::DecisionRecord rec;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->LastDecision(&rec));
  if (index >= rec.candidates.size()) {
    return Fail(navigator, StatusCode::kIndexOutOfRange,
                "candidate index " + std::to_string(index) + " is not below " +
                    std::to_string(rec.candidates.size()));
  }
  cv::Mat image;
  INTENTNAV_RECORD_IF_ERROR(navigator,
                            navigator->nav->CandidateImage(static_cast<int32_t>(index), &image));
  return CopyImage(navigator, image, "candidate image", rgb, capacity, width, height);
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_render_bev(const intentnav_navigator* navigator,
                                                int32_t draw_ids, uint8_t* rgb, size_t capacity,
                                                int32_t* width, int32_t* height) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (const intentnav_status st = CheckImageArgs(navigator, rgb, capacity, width, height);
      st != INTENTNAV_OK) {
    return st;
  }
  cv::Mat image;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->RenderBev(draw_ids != 0, &image));
  return CopyImage(navigator, image, "BEV", rgb, capacity, width, height);
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_save_bev_png(const intentnav_navigator* navigator,
                                                  int32_t draw_ids, const char* path) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (path == nullptr) return Fail(navigator, StatusCode::kNullArgument, "path is NULL");
  // OpenCV picks the format from the extension: without this check "bev.jpg" would be a
  // JPEG and "bev.tiff" a TIFF from a function that promises PNG.
  const std::string file(path);
  std::string ext = file.size() >= 4 ? file.substr(file.size() - 4) : std::string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".png") {
    return Fail(navigator, StatusCode::kInvalidArgument,
                "path " + intentnav::config::Echo(file) + " does not end in .png (PNG only)");
  }
  cv::Mat image;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->RenderBev(draw_ids != 0, &image));
  const Status saved = intentnav::render::SaveBevPng(image, path);
  if (saved.code() == StatusCode::kIo) {
    // The renderer's message quotes the whole path: echo it cut to 64 bytes instead.
    return Fail(navigator, StatusCode::kIo,
                "cannot write the BEV to " + intentnav::config::Echo(file));
  }
  return Record(navigator, saved);
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_prompt(const intentnav_navigator* navigator, char* text,
                                                size_t capacity, size_t* length) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (length == nullptr) return Fail(navigator, StatusCode::kNullArgument, "length is NULL");
  if (text == nullptr && capacity > 0) {
    return Fail(navigator, StatusCode::kNullArgument, "text is NULL with a non-zero capacity");
  }
  intentnav::runtime::DecisionRecord rec;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->LastDecision(&rec));
  const std::string& prompt = rec.prompt.text;
  *length = prompt.size();
  if (text == nullptr) return INTENTNAV_OK;
  if (capacity <= prompt.size()) {
    return Fail(navigator, StatusCode::kBufferTooSmall,
                "capacity " + std::to_string(capacity) + " is below the " +
                    std::to_string(prompt.size() + 1) + " bytes of the prompt and its NUL");
  }
  std::memcpy(text, prompt.c_str(), prompt.size() + 1);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

// ------------------------------------------------------------------ plug-ins and callbacks

intentnav_status intentnav_navigator_set_selector(intentnav_navigator* navigator,
                                                  const intentnav_selector_plugin* plugin) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (plugin == nullptr) return Record(navigator, navigator->nav->SetSelector(nullptr));
  INTENTNAV_RECORD_IF_ERROR(
      navigator,
      CheckStructSize(plugin, offsetof(intentnav_selector_plugin, wants_images) + sizeof(int32_t),
                      "intentnav_selector_plugin"));
  if (plugin->select == nullptr) {
    return Fail(navigator, StatusCode::kNullArgument, "plugin->select is NULL");
  }
  return Record(navigator, navigator->nav->SetSelector(
                               std::make_unique<CSelector>(*plugin, navigator->nav.get())));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_set_waypoint_callback(intentnav_navigator* navigator,
                                                           intentnav_waypoint_fn fn,
                                                           void* user_data) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  intentnav::runtime::WaypointCallback callback;
  if (fn != nullptr) {
    callback = [fn, user_data](const intentnav::runtime::WaypointEvent& e) {
      intentnav_waypoint_event v{};
      v.struct_size = sizeof(v);
      v.kind = static_cast<int32_t>(e.kind);
      v.stamp = e.stamp;
      v.x = e.waypoint.position.x();
      v.y = e.waypoint.position.y();
      v.is_target = e.waypoint.is_target ? 1 : 0;
      v.decision = e.decision;
      fn(&v, user_data);
    };
  }
  navigator->nav->SetWaypointCallback(std::move(callback));
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

// ------------------------------------------------------------------ planning and latency

intentnav_status intentnav_navigator_plan_path(const intentnav_navigator* navigator, double goal_x,
                                               double goal_y, double* xy, size_t capacity_points,
                                               size_t* count) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (count == nullptr) return Fail(navigator, StatusCode::kNullArgument, "count is NULL");
  if (xy == nullptr && capacity_points > 0) {
    return Fail(navigator, StatusCode::kNullArgument, "xy is NULL with a non-zero capacity");
  }
  if (!std::isfinite(goal_x) || !std::isfinite(goal_y)) {
    return Fail(navigator, StatusCode::kNonFinite, "path goal contains NaN or inf");
  }
  std::vector<Eigen::Vector2d> path;
  INTENTNAV_RECORD_IF_ERROR(navigator,
                            navigator->nav->PlanPath(Eigen::Vector2d(goal_x, goal_y), &path));
  *count = path.size();
  if (xy == nullptr) return INTENTNAV_OK;
  if (capacity_points < path.size()) {
    return Fail(navigator, StatusCode::kBufferTooSmall,
                "capacity " + std::to_string(capacity_points) + " is below the " +
                    std::to_string(path.size()) + " path points");
  }
  for (std::size_t i = 0; i < path.size(); ++i) {
    xy[2 * i] = path[i].x();
    xy[2 * i + 1] = path[i].y();
  }
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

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
  if (module < INTENTNAV_LATENCY_MAP_UPDATE || module > INTENTNAV_LATENCY_CYCLE) {
    return Fail(navigator, StatusCode::kInvalidArgument,
                "latency module " + std::to_string(module) + " is not MAP_UPDATE..CYCLE (0..4)");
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

// ------------------------------------------------------------------ waypoint follower

intentnav_status intentnav_follower_options_default(intentnav_follower_options* options) {
  INTENTNAV_CAPI_BEGIN
  if (options == nullptr) return Fail(nullptr, StatusCode::kNullArgument, "options is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      nullptr, CheckStructSize(
                   options, offsetof(intentnav_follower_options, sweep_turn_rate) + sizeof(double),
                   "intentnav_follower_options"));
  const intentnav::runtime::WaypointFollowerOptions d;
  intentnav_follower_options v{};
  v.lookahead = d.follower.lookahead;
  v.turn_angle = d.follower.turn_angle;
  v.goal_tolerance = d.follower.goal_tolerance;
  v.max_speed = d.follower.max_speed;
  v.max_turn_rate = d.follower.max_turn_rate;
  v.heading_gain = d.follower.heading_gain;
  v.stuck_steps = d.follower.stuck_steps;
  v.stuck_distance = d.follower.stuck_distance;
  v.replan_period = d.replan_period;
  v.max_failed_plans = d.max_failed_plans;
  v.sweep_turn_rate = d.sweep_turn_rate;
  CopyOut(options, v);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(nullptr)
}

intentnav_status intentnav_follower_create(intentnav_navigator* navigator,
                                           const intentnav_follower_options* options,
                                           intentnav_follower** out) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (out == nullptr) return Fail(navigator, StatusCode::kNullArgument, "out is NULL");
  *out = nullptr;
  intentnav::runtime::WaypointFollowerOptions o;
  if (options != nullptr) {
    INTENTNAV_RECORD_IF_ERROR(
        navigator,
        CheckStructSize(options,
                        offsetof(intentnav_follower_options, sweep_turn_rate) + sizeof(double),
                        "intentnav_follower_options"));
    INTENTNAV_RECORD_IF_ERROR(navigator, ToFollowerOptions(*options, &o));
  }
  auto f = std::make_unique<intentnav_follower>();
  f->handle = navigator;
  f->follower = std::make_unique<intentnav::runtime::WaypointFollower>(navigator->nav.get(), o);
  *out = f.release();
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

void intentnav_follower_destroy(intentnav_follower* follower) {
  try {
    delete follower;
  } catch (...) {
    // Destructors do not throw; the firewall stays anyway.
  }
}

intentnav_status intentnav_follower_next_action(intentnav_follower* follower,
                                                const intentnav_update_result* update, double x,
                                                double y, double yaw, int32_t* action,
                                                int32_t* outcome) {
  INTENTNAV_REQUIRE_FOLLOWER(follower);
  INTENTNAV_CAPI_BEGIN
  if (action == nullptr) return Fail(follower->handle, StatusCode::kNullArgument, "action is NULL");
  intentnav::runtime::UpdateResult u;
  if (const intentnav_status st = FollowerInput(follower, update, x, y, yaw, &u);
      st != INTENTNAV_OK) {
    return st;
  }
  std::lock_guard<std::mutex> lock(follower->mutex);
  intentnav::planning::DiscreteAction a = intentnav::planning::DiscreteAction::kStop;
  intentnav::runtime::FollowOutcome o = intentnav::runtime::FollowOutcome::kStopped;
  if (const Status s = follower->follower->NextAction(u, Eigen::Vector2d(x, y), yaw, &a, &o);
      !s.ok()) {
    return Record(follower->handle, s);
  }
  *action = static_cast<int32_t>(a);
  if (outcome) *outcome = static_cast<int32_t>(o);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(follower->handle)
}

intentnav_status intentnav_follower_next_velocity(intentnav_follower* follower,
                                                  const intentnav_update_result* update, double x,
                                                  double y, double yaw, double* vx, double* vy,
                                                  double* wz, int32_t* outcome) {
  INTENTNAV_REQUIRE_FOLLOWER(follower);
  INTENTNAV_CAPI_BEGIN
  if (vx == nullptr || vy == nullptr || wz == nullptr) {
    return Fail(follower->handle, StatusCode::kNullArgument, "vx, vy or wz is NULL");
  }
  intentnav::runtime::UpdateResult u;
  if (const intentnav_status st = FollowerInput(follower, update, x, y, yaw, &u);
      st != INTENTNAV_OK) {
    return st;
  }
  std::lock_guard<std::mutex> lock(follower->mutex);
  intentnav::planning::VelocityCommand c;
  intentnav::runtime::FollowOutcome o = intentnav::runtime::FollowOutcome::kStopped;
  if (const Status s = follower->follower->NextVelocity(u, Eigen::Vector2d(x, y), yaw, &c, &o);
      !s.ok()) {
    return Record(follower->handle, s);
  }
  *vx = c.vx;
  *vy = c.vy;
  *wz = c.wz;
  if (outcome) *outcome = static_cast<int32_t>(o);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(follower->handle)
}

intentnav_status intentnav_follower_get_info(const intentnav_follower* follower,
                                             intentnav_follower_info* info) {
  INTENTNAV_REQUIRE_FOLLOWER(follower);
  INTENTNAV_CAPI_BEGIN
  if (info == nullptr) return Fail(follower->handle, StatusCode::kNullArgument, "info is NULL");
  if (const Status s =
          CheckStructSize(info, offsetof(intentnav_follower_info, path_points) + sizeof(uint32_t),
                          "intentnav_follower_info");
      !s.ok()) {
    return Record(follower->handle, s);
  }
  const intentnav_follower* f = follower;
  std::lock_guard<std::mutex> lock(f->mutex);
  intentnav_follower_info v{};
  v.wants_new_decision = f->follower->wants_new_decision() ? 1 : 0;
  v.replans = f->follower->replans();
  v.stuck_events = f->follower->stuck_events();
  v.path_points = static_cast<uint32_t>(f->follower->path().size());
  CopyOut(info, v);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(follower->handle)
}

intentnav_status intentnav_follower_reset(intentnav_follower* follower) {
  INTENTNAV_REQUIRE_FOLLOWER(follower);
  INTENTNAV_CAPI_BEGIN
  std::lock_guard<std::mutex> lock(follower->mutex);
  follower->follower->Reset();
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(follower->handle)
}

}  // extern "C"
