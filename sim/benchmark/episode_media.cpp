#include "intentnav/sim/benchmark/episode_media.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace intentnav::sim {
namespace {

void Label(cv::Mat* img, const std::string& text, cv::Point at, double scale = 0.45) {
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
}

}  // namespace

Status RenderEpisodeMap(const runtime::Navigator& nav, const House& house, const Episode& episode,
                        const ClosedLoopResult& result, int s, cv::Mat* bgr) {
  if (bgr == nullptr) return Status(StatusCode::kNullArgument, "image output is NULL");
  if (s < 1 || s > 8) return Status(StatusCode::kInvalidArgument, "pixels_per_cell must be 1..8");
  map::CellRect win;
  INTENTNAV_RETURN_IF_ERROR(nav.Window(runtime::MapWindow::kGlobal, &win));
  const std::size_t stride = static_cast<std::size_t>(win.cols);
  std::vector<uint8_t> occ(win.area()), exp(win.area()), traj(win.area());
  INTENTNAV_RETURN_IF_ERROR(
      nav.ReadLayer(runtime::MapWindow::kGlobal, map::Layer::kOccupancy, occ.data(), stride));
  INTENTNAV_RETURN_IF_ERROR(
      nav.ReadLayer(runtime::MapWindow::kGlobal, map::Layer::kExplored, exp.data(), stride));
  INTENTNAV_RETURN_IF_ERROR(
      nav.ReadLayer(runtime::MapWindow::kGlobal, map::Layer::kTrajectory, traj.data(), stride));

  // Crop: the house plus 1 m, north-up (row grows as y decreases).
  const double r = nav.resolution();
  const map::GridGeometry g(r);
  const map::CellIndex nw = g.WorldToCell(house.bounds_min.x() - 1.0, house.bounds_max.y() + 1.0);
  const map::CellIndex se = g.WorldToCell(house.bounds_max.x() + 1.0, house.bounds_min.y() - 1.0);
  const map::CellRect crop{nw.row, nw.col, se.row - nw.row + 1, se.col - nw.col + 1};
  constexpr int kHeader = 44;
  cv::Mat cells(crop.rows, crop.cols, CV_8UC3, cv::Scalar(128, 128, 128));
  for (int32_t rr = 0; rr < crop.rows; ++rr) {
    const int32_t row = crop.row0 + rr;
    if (row < win.row0 || row >= win.row0 + win.rows) continue;
    for (int32_t cc = 0; cc < crop.cols; ++cc) {
      const int32_t col = crop.col0 + cc;
      if (col < win.col0 || col >= win.col0 + win.cols) continue;
      const std::size_t i = static_cast<std::size_t>(row - win.row0) * stride + (col - win.col0);
      cv::Vec3b& px = cells.at<cv::Vec3b>(rr, cc);
      if (occ[i]) {
        px = cv::Vec3b(0, 0, 0);
      } else if (exp[i]) {
        px = traj[i] ? cv::Vec3b(250, 225, 205) : cv::Vec3b(255, 255, 255);
      }
    }
  }
  cv::Mat map_img;
  cv::resize(cells, map_img, cv::Size(crop.cols * s, crop.rows * s), 0, 0, cv::INTER_NEAREST);
  cv::Mat img(map_img.rows + kHeader, std::max(map_img.cols, 420), CV_8UC3,
              cv::Scalar(255, 255, 255));
  map_img.copyTo(img(cv::Rect(0, kHeader, map_img.cols, map_img.rows)));
  const auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((x / r - crop.col0) * s - 0.5)),
                     kHeader + static_cast<int>(std::lround((-y / r - crop.row0) * s - 0.5)));
  };
  // Goal objects and their view points.
  const cv::Scalar orange(0, 140, 255), magenta(255, 0, 255);
  for (const GoalInstance& gi : episode.goals) {
    for (const Eigen::Vector2d& v : gi.view_points)
      cv::circle(img, px(v.x(), v.y()), std::max(1, s / 2), cv::Scalar(150, 200, 255), cv::FILLED);
  }
  for (const GoalInstance& gi : episode.goals) {
    cv::rectangle(img, px(gi.min.x(), gi.max.y()), px(gi.max.x(), gi.min.y()), orange, 2);
  }
  // Trajectory, start and end.
  const auto& steps = result.recorded.steps;
  for (std::size_t i = 1; i < steps.size(); ++i) {
    cv::line(img, px(steps[i - 1].state.position.x(), steps[i - 1].state.position.y()),
             px(steps[i].state.position.x(), steps[i].state.position.y()), cv::Scalar(200, 60, 0),
             2, cv::LINE_AA);
  }
  if (!steps.empty()) {
    const AgentState& a = steps.front().state;
    cv::circle(img, px(a.position.x(), a.position.y()), 3 * s, cv::Scalar(0, 170, 0), cv::FILLED);
    const AgentState& b = steps.back().state;
    const cv::Point pb = px(b.position.x(), b.position.y());
    cv::circle(img, pb, 3 * s, cv::Scalar(0, 0, 230), cv::FILLED);
    cv::line(img, pb,
             px(b.position.x() + 0.5 * std::cos(b.yaw), b.position.y() + 0.5 * std::sin(b.yaw)),
             cv::Scalar(0, 0, 230), 2, cv::LINE_AA);
  }
  if (const auto t = nav.target(); t.has_value()) {
    cv::drawMarker(img, px(t->waypoint.x(), t->waypoint.y()), magenta, cv::MARKER_CROSS, 6 * s, 2);
    cv::circle(img, px(t->object.x(), t->object.y()), 2 * s, magenta, 1, cv::LINE_AA);
  }
  const EpisodeMetrics& m = result.metrics;
  char line[256];
  std::snprintf(line, sizeof line, "%s  goal: %s  %s", episode.episode_id.c_str(),
                episode.object_category.c_str(), m.success ? "SUCCESS" : "failure");
  cv::putText(img, line, cv::Point(6, 17), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  std::snprintf(line, sizeof line,
                "actions %d  SPL %.2f  DTG %.2f m  end: %s  (start green, end red)", result.actions,
                m.spl, m.dtg, runtime::NavStateName(result.final_state));
  cv::putText(img, line, cv::Point(6, 36), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  *bgr = img;
  return Status::Ok();
}

Status WriteEpisodeMap(const runtime::Navigator& nav, const House& house, const Episode& episode,
                       const ClosedLoopResult& result, const std::string& path) {
  cv::Mat img;
  INTENTNAV_RETURN_IF_ERROR(RenderEpisodeMap(nav, house, episode, result, 2, &img));
  if (!cv::imwrite(path, img)) return Status(StatusCode::kIo, "cannot write '" + path + "'");
  return Status::Ok();
}

Status EpisodeVideo::Open(const std::string& path, double fps, int frame_width, int frame_height,
                          const std::string& title) {
  if (!(fps > 0.0) || frame_width < 16 || frame_height < 16)
    return Status(StatusCode::kInvalidArgument, "video fps and frame size must be positive");
  width_ = frame_width;
  height_ = frame_height;
  path_ = path;
  title_ = title;
  frames_ = 0;
  // Frame: RGB (frame_width x frame_height) | BEV scaled to frame_height x frame_height.
  const cv::Size size(frame_width + frame_height, frame_height);
  if (!writer_.open(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, size, true))
    return Status(StatusCode::kIo, "cannot open video '" + path + "' (MJPG)");
  canvas_.create(size, CV_8UC3);
  return Status::Ok();
}

Status EpisodeVideo::Add(const ClosedLoopStepView& v) {
  if (!writer_.isOpened()) return Status::Ok();
  if (v.frame == nullptr || v.navigator == nullptr)
    return Status(StatusCode::kNullArgument, "step view without frame or navigator");
  if (v.frame->width != width_ || v.frame->height != height_)
    return Status(StatusCode::kSizeMismatch, "frame size differs from the video's");
  const cv::Mat rgb(height_, width_, CV_8UC3, const_cast<uint8_t*>(v.frame->rgb.data()));
  cv::Mat left = canvas_(cv::Rect(0, 0, width_, height_));
  cv::cvtColor(rgb, left, cv::COLOR_RGB2BGR);
  cv::Mat right = canvas_(cv::Rect(width_, 0, height_, height_));
  if (v.navigator->RenderBev(true, &bev_).ok() && !bev_.empty()) {
    cv::Mat scaled;
    cv::resize(bev_, scaled, cv::Size(height_, height_), 0, 0, cv::INTER_NEAREST);
    cv::cvtColor(scaled, right, cv::COLOR_RGB2BGR);
  } else {
    right.setTo(cv::Scalar(128, 128, 128));
  }
  char line[200];
  std::snprintf(line, sizeof line, "%s", title_.c_str());
  Label(&canvas_, line, cv::Point(8, 20));
  std::snprintf(line, sizeof line, "step %d  t %.2f s  %s  %s", v.step, v.stamp,
                ActionName(v.action), v.update ? runtime::NavStateName(v.update->state) : "");
  Label(&canvas_, line, cv::Point(8, 42));
  writer_.write(canvas_);
  ++frames_;
  return Status::Ok();
}

Status EpisodeVideo::Close() {
  if (!writer_.isOpened()) return Status(StatusCode::kNotReady, "video is not open");
  writer_.release();
  std::error_code ec;
  const auto size = std::filesystem::file_size(path_, ec);
  if (ec || size == 0 || frames_ == 0)
    return Status(StatusCode::kIo, "video '" + path_ + "' is missing or empty");
  return Status::Ok();
}

}  // namespace intentnav::sim
