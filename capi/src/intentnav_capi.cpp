// The C API: argument checks, struct conversion and the exception firewall. Every entry
// point is wrapped in INTENTNAV_CAPI_BEGIN / INTENTNAV_CAPI_END so no C++ exception crosses
// the boundary; failures are recorded as the handle's (or this thread's) last error.
#include "intentnav/intentnav.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include "intentnav/config/yaml_config.h"
#include "intentnav/core/log.h"
#include "intentnav/core/status.h"
#include "intentnav/runtime/navigator.h"

using intentnav::Status;
using intentnav::StatusCode;

struct intentnav_navigator {
  std::unique_ptr<intentnav::runtime::Navigator> nav;
  mutable std::mutex mutex;  // guards last_error and frontiers
  mutable std::string last_error;
  std::vector<intentnav::frontier::Frontier> frontiers;
};

namespace {

// Status values are the same numbers on both sides of the boundary.
static_assert(static_cast<int>(StatusCode::kNotReady) == INTENTNAV_ERROR_NOT_READY, "pinned");
static_assert(static_cast<int>(StatusCode::kInternal) == INTENTNAV_ERROR_INTERNAL, "pinned");
static_assert(static_cast<int>(StatusCode::kStructSize) == INTENTNAV_ERROR_STRUCT_SIZE, "pinned");

thread_local std::string t_handleless_error;
thread_local std::string t_returned_error;

intentnav_status Record(const intentnav_navigator* handle, const Status& status) {
  if (status.ok()) return INTENTNAV_OK;
  const std::string text =
      std::string(intentnav::StatusCodeName(status.code())) + ": " + status.message();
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

extern "C" {

uint32_t intentnav_version(void) { return INTENTNAV_VERSION_NUMBER; }

const char* intentnav_version_string(void) {
#define INTENTNAV_STR2(x) #x
#define INTENTNAV_STR(x) INTENTNAV_STR2(x)
  return INTENTNAV_STR(INTENTNAV_VERSION_MAJOR) "." INTENTNAV_STR(
      INTENTNAV_VERSION_MINOR) "." INTENTNAV_STR(INTENTNAV_VERSION_PATCH);
}

const char* intentnav_status_name(intentnav_status status) {
  if (status < INTENTNAV_OK || status > INTENTNAV_ERROR_NOT_READY) return "UNKNOWN_STATUS";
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
  if (const Status s = CheckVersion(api_version); !s.ok()) return Record(nullptr, s);
  intentnav::runtime::NavigatorOptions options;
  if (yaml_text != nullptr) {
    if (const Status s = intentnav::config::ParseNavigatorOptions(yaml_text, &options); !s.ok()) {
      return Record(nullptr, s);
    }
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
  if (const Status s = CheckVersion(api_version); !s.ok()) return Record(nullptr, s);
  intentnav::runtime::NavigatorOptions options;
  if (const Status s = intentnav::config::LoadNavigatorOptionsFile(path, &options); !s.ok()) {
    return Record(nullptr, s);
  }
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
  if (const Status s = CheckStructSize(
          pose, offsetof(intentnav_pose, orientation) + 4 * sizeof(double), "intentnav_pose");
      !s.ok()) {
    return Record(navigator, s);
  }
  intentnav::Pose3 body;
  if (const Status s = ToPose(pose->position, pose->orientation, "pose", &body); !s.ok()) {
    return Record(navigator, s);
  }
  return Record(navigator, navigator->nav->PushPose(pose->stamp, body));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_push_depth(intentnav_navigator* navigator,
                                                const intentnav_depth_frame* frame) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (frame == nullptr) return Fail(navigator, StatusCode::kNullArgument, "depth frame is NULL");
  if (const Status s = CheckStructSize(
          frame, offsetof(intentnav_depth_frame, camera_orientation) + 4 * sizeof(double),
          "intentnav_depth_frame");
      !s.ok()) {
    return Record(navigator, s);
  }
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
  f.intrinsics = {frame->fx, frame->fy, frame->cx, frame->cy};
  if (frame->has_camera_pose) {
    f.has_camera_pose = true;
    if (const Status s = ToPose(frame->camera_position, frame->camera_orientation, "camera pose",
                                &f.camera_pose);
        !s.ok()) {
      return Record(navigator, s);
    }
  }
  return Record(navigator, navigator->nav->PushDepth(f));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_push_lidar(intentnav_navigator* navigator,
                                                const intentnav_lidar_scan* scan) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (scan == nullptr) return Fail(navigator, StatusCode::kNullArgument, "LiDAR scan is NULL");
  if (const Status s = CheckStructSize(
          scan, offsetof(intentnav_lidar_scan, frame) + sizeof(int32_t), "intentnav_lidar_scan");
      !s.ok()) {
    return Record(navigator, s);
  }
  if (scan->frame != INTENTNAV_POINTS_SENSOR && scan->frame != INTENTNAV_POINTS_WORLD) {
    return Fail(navigator, StatusCode::kInvalidArgument,
                "LiDAR frame " + std::to_string(scan->frame) + " is not SENSOR (0) or WORLD (1)");
  }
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
  if (const Status s =
          CheckStructSize(info, offsetof(intentnav_window_info, agent_col) + sizeof(int32_t),
                          "intentnav_window_info");
      !s.ok()) {
    return Record(navigator, s);
  }
  if (const Status s = CheckWindow(window); !s.ok()) return Record(navigator, s);
  intentnav::map::CellRect rect;
  if (const Status s =
          navigator->nav->Window(static_cast<intentnav::runtime::MapWindow>(window), &rect);
      !s.ok()) {
    return Record(navigator, s);
  }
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
  if (const Status s = CheckWindow(window); !s.ok()) return Record(navigator, s);
  if (layer < INTENTNAV_LAYER_OCCUPANCY || layer > INTENTNAV_LAYER_TRAJECTORY) {
    return Fail(navigator, StatusCode::kInvalidArgument,
                "layer " + std::to_string(layer) + " is not OCCUPANCY..TRAJECTORY (0..3)");
  }
  const auto w = static_cast<intentnav::runtime::MapWindow>(window);
  intentnav::map::CellRect rect;
  if (const Status s = navigator->nav->Window(w, &rect); !s.ok()) return Record(navigator, s);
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
  if (const Status s = navigator->nav->ExtractFrontiers(&found); !s.ok()) {
    return Record(navigator, s);
  }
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
  if (const Status s = CheckStructSize(
          out, offsetof(intentnav_frontier, size_cells) + sizeof(uint32_t), "intentnav_frontier");
      !s.ok()) {
    return Record(navigator, s);
  }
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
  if (const Status s =
          CheckStructSize(stats, offsetof(intentnav_map_stats, memory_bytes) + sizeof(uint64_t),
                          "intentnav_map_stats");
      !s.ok()) {
    return Record(navigator, s);
  }
  intentnav_map_stats v{};
  v.struct_size = stats->struct_size;
  v.memory_bytes = navigator->nav->map_memory_bytes();
  v.tiles = v.memory_bytes / sizeof(intentnav::map::TiledGrid::Tile);
  std::memcpy(stats, &v, std::min<std::size_t>(stats->struct_size, sizeof(v)));
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

}  // extern "C"
