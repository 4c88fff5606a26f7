#include "intentnav/sim/benchmark/soak.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "intentnav/runtime/navigator.h"
#include "intentnav/sim/closed_loop/house_world.h"

namespace intentnav::sim {

double ResidentMemoryMiB() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return 0.0;
  long size = 0, resident = 0;
  const int n = std::fscanf(f, "%ld %ld", &size, &resident);
  std::fclose(f);
  if (n != 2) return 0.0;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
         (1024.0 * 1024.0);
}

Status RunSoak(const std::vector<Episode>& episodes, const SoakOptions& options, SoakResult* result,
               const std::function<void(const SoakSample&)>& on_sample) {
  if (result == nullptr) return Status(StatusCode::kNullArgument, "soak result is NULL");
  if (episodes.empty()) return Status(StatusCode::kInvalidArgument, "soak needs episodes");
  if (options.steps < 1 || options.sample_every < 1) {
    return Status(StatusCode::kInvalidArgument, "soak steps and sample_every must be >= 1");
  }
  INTENTNAV_RETURN_IF_ERROR(ValidateClosedLoopOptions(options.closed_loop));
  std::unique_ptr<runtime::Navigator> navigator;
  INTENTNAV_RETURN_IF_ERROR(runtime::Navigator::Create(options.navigator, &navigator));

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  SoakResult r;
  int64_t steps = 0;
  int64_t next_sample = 0;
  const auto sample = [&](int32_t episode) {
    SoakSample s;
    s.step = steps;
    s.episode = episode;
    s.rss_mb = ResidentMemoryMiB();
    s.navigator_mb = static_cast<double>(navigator->memory_bytes()) / (1024.0 * 1024.0);
    s.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    r.samples.push_back(s);
    if (on_sample) on_sample(s);
    next_sample = steps + options.sample_every;
  };
  sample(0);
  std::unique_ptr<HouseWorld> world;
  for (std::size_t i = 0; steps < options.steps; i = (i + 1) % episodes.size()) {
    const Episode& e = episodes[i];
    if (!world || world->seed() != e.house_seed) {
      world.reset();  // one house in memory at a time, as the benchmark's workers do
      INTENTNAV_RETURN_IF_ERROR(HouseWorld::Create(e.house_seed, EpisodeOptions{}.body, &world));
    }
    ++r.episodes;
    const int32_t episode = r.episodes;
    // The observer sees every action; sampling there keeps the period exact across episodes.
    const ClosedLoopObserver observer = [&](const ClosedLoopStepView&) {
      ++steps;
      if (steps >= next_sample) sample(episode);
    };
    ClosedLoopResult out;
    INTENTNAV_RETURN_IF_ERROR(
        RunClosedLoopEpisode(navigator.get(), world.get(), e, options.closed_loop, &out, observer));
    if (out.metrics.success) ++r.successes;
    if (!out.navigator_error.ok()) ++r.navigator_errors;
  }
  if (r.samples.back().step != steps) sample(r.episodes);
  r.steps = steps;
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  for (const SoakSample& s : r.samples) {
    double& half = 2 * s.step <= steps ? r.rss_first_half_max_mb : r.rss_second_half_max_mb;
    half = std::max(half, s.rss_mb);
    r.navigator_max_mb = std::max(r.navigator_max_mb, s.navigator_mb);
  }
  r.rss_growth_mb = r.rss_second_half_max_mb - r.rss_first_half_max_mb;
  *result = std::move(r);
  return Status::Ok();
}

Status WriteSoakCsv(const SoakResult& result, const std::string& path) {
  std::ofstream f(path);
  if (!f) return Status(StatusCode::kIo, "cannot write " + path);
  f << "step,episode,rss_mib,navigator_mib,wall_seconds\n";
  for (const SoakSample& s : result.samples) {
    f << s.step << ',' << s.episode << ',' << s.rss_mb << ',' << s.navigator_mb << ','
      << s.wall_seconds << '\n';
  }
  f.close();
  if (!f) return Status(StatusCode::kIo, "cannot write " + path);
  return Status::Ok();
}

namespace {

// One panel: a series against actions with its own scale (RSS is hundreds of MiB, the
// navigator's own memory a few, so they do not share an axis).
void DrawPanel(cv::Mat* img, cv::Rect area, const std::vector<SoakSample>& samples,
               double SoakSample::*field, const std::string& title, const cv::Scalar& colour) {
  double hi = 0.0;
  for (const SoakSample& s : samples) hi = std::max(hi, s.*field);
  hi = hi > 0.0 ? hi * 1.15 : 1.0;
  const double max_step = std::max<double>(1.0, static_cast<double>(samples.back().step));
  const auto px = [&](double step, double v) {
    return cv::Point(area.x + static_cast<int>(area.width * step / max_step),
                     area.y + area.height - static_cast<int>(area.height * v / hi));
  };
  const cv::Scalar grid(225, 225, 225), axis(0, 0, 0);
  char label[48];
  for (int k = 0; k <= 4; ++k) {
    const double v = hi * k / 4.0;
    cv::line(*img, px(0, v), px(max_step, v), grid, 1);
    std::snprintf(label, sizeof(label), "%.1f", v);
    cv::putText(*img, label, px(0, v) + cv::Point(-55, 5), cv::FONT_HERSHEY_SIMPLEX, 0.42, axis, 1,
                cv::LINE_AA);
    const double st = max_step * k / 4.0;
    std::snprintf(label, sizeof(label), "%.1fk", st / 1000.0);
    cv::putText(*img, label, px(st, 0) + cv::Point(-14, 18), cv::FONT_HERSHEY_SIMPLEX, 0.42, axis,
                1, cv::LINE_AA);
  }
  cv::rectangle(*img, area, axis, 1);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    cv::line(*img, px(samples[i - 1].step, samples[i - 1].*field),
             px(samples[i].step, samples[i].*field), colour, 2, cv::LINE_AA);
  }
  cv::putText(*img, title, {area.x, area.y - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1,
              cv::LINE_AA);
}

}  // namespace

Status WriteSoakPlot(const SoakResult& result, const std::string& path) {
  if (result.samples.empty()) return Status(StatusCode::kInvalidArgument, "no soak samples");
  constexpr int kW = 900, kH = 560, kLeft = 70, kRight = 20;
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(255, 255, 255));
  char title[200];
  std::snprintf(title, sizeof(title),
                "soak: %lld actions, %d episodes, one Navigator; RSS max %.1f / %.1f MiB "
                "(1st / 2nd half)",
                static_cast<long long>(result.steps), result.episodes, result.rss_first_half_max_mb,
                result.rss_second_half_max_mb);
  cv::putText(img, title, {kLeft, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  DrawPanel(&img, cv::Rect(kLeft, 60, kW - kLeft - kRight, 190), result.samples,
            &SoakSample::rss_mb, "process resident memory (MiB)", cv::Scalar(200, 60, 0));
  DrawPanel(&img, cv::Rect(kLeft, 310, kW - kLeft - kRight, 190), result.samples,
            &SoakSample::navigator_mb, "Navigator::memory_bytes (MiB): map tiles, memories, poses",
            cv::Scalar(0, 120, 230));
  cv::putText(img, "actions", {kW / 2 - 20, kH - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  if (!cv::imwrite(path, img)) return Status(StatusCode::kIo, "cannot write " + path);
  return Status::Ok();
}

}  // namespace intentnav::sim
