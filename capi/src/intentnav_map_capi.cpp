// The C API's map queries: the local and global windows, layer reads, frontiers and their
// cells, map memory, and paths planned on the map. Getters that fill caller buffers follow
// the size-query convention of output_buffer.h.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "capi_internal.h"
#include "intentnav/intentnav.h"
#include "intentnav/runtime/navigator.h"
#include "output_buffer.h"

using intentnav::Status;
using intentnav::StatusCode;
using namespace intentnav::capi;

namespace {

Status CheckWindow(int32_t window) {
  if (window != INTENTNAV_WINDOW_LOCAL && window != INTENTNAV_WINDOW_GLOBAL) {
    return Status(StatusCode::kInvalidArgument,
                  "window " + std::to_string(window) + " is not LOCAL (0) or GLOBAL (1)");
  }
  return Status::Ok();
}

}  // namespace

extern "C" {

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
  CopyOut(info, v);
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
  INTENTNAV_RECORD_IF_ERROR(navigator, CheckOutputBuffer(out, capacity, "out"));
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
  if (out != nullptr) {
    INTENTNAV_RECORD_IF_ERROR(
        navigator, CheckStructSize(out, offsetof(intentnav_frontier, size_cells) + sizeof(uint32_t),
                                   "intentnav_frontier"));
  }
  // Elements are laid out with the caller's struct size, so older callers keep working.
  return Record(navigator, CopyToCaller(out, capacity, snapshot.size(), "frontiers",
                                        [&] { CopyOutArray(out, snapshot); }));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_frontier_cells(const intentnav_navigator* navigator,
                                                        size_t index, int32_t* rowcol,
                                                        size_t capacity_cells, size_t* count) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (count == nullptr) return Fail(navigator, StatusCode::kNullArgument, "count is NULL");
  INTENTNAV_RECORD_IF_ERROR(navigator, CheckOutputBuffer(rowcol, capacity_cells, "rowcol"));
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
  return Record(navigator, CopyToCaller(rowcol, capacity_cells, cells.size(), "cells", [&] {
                  for (std::size_t i = 0; i < cells.size(); ++i) {
                    rowcol[2 * i] = cells[i].row;
                    rowcol[2 * i + 1] = cells[i].col;
                  }
                }));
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
  v.memory_bytes = navigator->nav->map_memory_bytes();
  v.tiles = v.memory_bytes / sizeof(intentnav::map::TiledGrid::Tile);
  CopyOut(stats, v);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_plan_path(const intentnav_navigator* navigator, double goal_x,
                                               double goal_y, double* xy, size_t capacity_points,
                                               size_t* count) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (count == nullptr) return Fail(navigator, StatusCode::kNullArgument, "count is NULL");
  INTENTNAV_RECORD_IF_ERROR(navigator, CheckOutputBuffer(xy, capacity_points, "xy"));
  if (!std::isfinite(goal_x) || !std::isfinite(goal_y)) {
    return Fail(navigator, StatusCode::kNonFinite, "path goal contains NaN or inf");
  }
  std::vector<Eigen::Vector2d> path;
  INTENTNAV_RECORD_IF_ERROR(navigator,
                            navigator->nav->PlanPath(Eigen::Vector2d(goal_x, goal_y), &path));
  *count = path.size();
  return Record(navigator, CopyToCaller(xy, capacity_points, path.size(), "path points", [&] {
                  for (std::size_t i = 0; i < path.size(); ++i) {
                    xy[2 * i] = path[i].x();
                    xy[2 * i + 1] = path[i].y();
                  }
                }));
  INTENTNAV_CAPI_END(navigator)
}

}  // extern "C"
