// Pictures of closed-loop episodes: the final map (the navigator's global-window layers,
// north-up, cropped to the house, with the full trajectory, the start, the goal objects and
// their view points, and the accepted target) as PNG, and a video with the RGB frame and the
// navigator's BEV (candidate IDs drawn) side by side per action (MJPG in .avi).
#pragma once

#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "intentnav/core/status.h"
#include "intentnav/runtime/navigator.h"
#include "intentnav/sim/closed_loop/closed_loop.h"
#include "intentnav/sim/world/house.h"

namespace intentnav::sim {

// BGR image of the final map (call before the navigator is Reset()). Layers: unexplored
// gray, explored free white, occupied black; trajectory blue, start green disc, end red
// disc with heading, goal objects orange outlines with their view points, the navigator's
// accepted target magenta. `pixels_per_cell` scales the 0.05 m cells.
Status RenderEpisodeMap(const runtime::Navigator& navigator, const House& house,
                        const Episode& episode, const ClosedLoopResult& result, int pixels_per_cell,
                        cv::Mat* bgr);
Status WriteEpisodeMap(const runtime::Navigator& navigator, const House& house,
                       const Episode& episode, const ClosedLoopResult& result,
                       const std::string& path);

// Side-by-side video of one episode: the RGB frame (640 x 480) | the BEV (448^2 scaled to
// the frame height), with the step, action and navigator state written on top.
class EpisodeVideo {
 public:
  // MJPG in an .avi container (works with Debian's OpenCV without extra codecs).
  Status Open(const std::string& path, double fps, int frame_width, int frame_height,
              const std::string& title);
  // Appends the frame of one action (ignores calls when not open).
  Status Add(const ClosedLoopStepView& step);
  // Finishes the file; kIo when it is missing or empty.
  Status Close();
  int frames() const { return frames_; }

 private:
  cv::VideoWriter writer_;
  std::string path_, title_;
  int width_ = 0, height_ = 0, frames_ = 0;
  cv::Mat bev_, canvas_;
};

}  // namespace intentnav::sim
