#include "intentnav/candidates/visual_memory.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "intentnav/codec/jpeg_codec.h"

namespace intentnav::candidates {

VisualMemory::VisualMemory(const VisualMemoryOptions& options) : options_(options) {}

MemoryKey VisualMemory::KeyOf(double x, double y) const {
  return MemoryKey{static_cast<int32_t>(std::floor(x / options_.key_resolution)),
                   static_cast<int32_t>(std::floor(y / options_.key_resolution))};
}

Status VisualMemory::Encode(const cv::Mat& rgb, std::vector<uint8_t>* jpeg) const {
  if (rgb.empty() || rgb.type() != CV_8UC3) {
    return Status(StatusCode::kUnsupportedEncoding, "memory frames must be 8-bit, 3-channel RGB");
  }
  cv::Mat small;
  if (rgb.cols > options_.stored_width) {
    const int h = std::max(
        1, static_cast<int>(
               std::lround(rgb.rows * static_cast<double>(options_.stored_width) / rgb.cols)));
    cv::resize(rgb, small, cv::Size(options_.stored_width, h), 0, 0, cv::INTER_AREA);
  } else {
    small = rgb;
  }
  // The bytes of cv::imencode(".jpg") on the BGR frame at this quality (codec/jpeg_codec.h).
  return codec::EncodeJpeg(small, codec::ChannelOrder::kRgb, options_.jpeg_quality, jpeg);
}

Status VisualMemory::RememberFrontier(double x, double y, const cv::Mat& rgb, double stamp,
                                      bool* stored) {
  if (stored) *stored = false;
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(stamp)) {
    return Status(StatusCode::kNonFinite, "memory position or stamp is not finite");
  }
  const MemoryKey key = KeyOf(x, y);
  auto it = index_.find(key);
  if (it != index_.end()) {
    entries_.splice(entries_.begin(), entries_, it->second);  // touched: most recent
    return Status::Ok();
  }
  Entry e{key, {}, stamp, next_id_++};
  INTENTNAV_RETURN_IF_ERROR(Encode(rgb, &e.jpeg));
  bytes_ += e.jpeg.size();
  entries_.push_front(std::move(e));
  index_[key] = entries_.begin();
  if (stored) *stored = true;
  Evict();
  return Status::Ok();
}

Status VisualMemory::RememberTarget(const cv::Mat& rgb, double stamp) {
  if (!std::isfinite(stamp)) return Status(StatusCode::kNonFinite, "target stamp is not finite");
  if (target_) return Status::Ok();  // the first frame of the accepted hypothesis is kept
  Entry e{{}, {}, stamp, next_id_++};
  INTENTNAV_RETURN_IF_ERROR(Encode(rgb, &e.jpeg));
  bytes_ += e.jpeg.size();
  target_ = std::move(e);
  Evict();
  return Status::Ok();
}

void VisualMemory::ClearTarget() {
  if (target_) bytes_ -= target_->jpeg.size();
  target_.reset();
}

void VisualMemory::Evict() {
  // The target frame is never evicted; frontier frames go least recently used first.
  while (!entries_.empty() &&
         (entries_.size() > options_.max_entries || bytes_ > options_.max_bytes)) {
    const Entry& last = entries_.back();
    bytes_ -= last.jpeg.size();
    index_.erase(last.key);
    entries_.pop_back();
  }
}

// A stored frame is this class's own encoding: one that does not decode is an internal error.
static Status Decode(const std::vector<uint8_t>& jpeg, cv::Mat* rgb) {
  const Status s = codec::DecodeJpeg(jpeg, codec::ChannelOrder::kRgb, rgb);
  if (s.ok() || s.code() == StatusCode::kOutOfMemory) return s;
  return Status(StatusCode::kInternal, "a stored memory frame does not decode: " + s.message());
}

Status VisualMemory::FrontierImage(double x, double y, cv::Mat* rgb) {
  if (rgb == nullptr) return Status(StatusCode::kNullArgument, "image output is NULL");
  auto it = index_.find(KeyOf(x, y));
  if (it == index_.end())
    return Status(StatusCode::kIndexOutOfRange, "no memory frame at this position");
  entries_.splice(entries_.begin(), entries_, it->second);
  return Decode(it->second->jpeg, rgb);
}

Status VisualMemory::TargetImage(cv::Mat* rgb) const {
  if (rgb == nullptr) return Status(StatusCode::kNullArgument, "image output is NULL");
  if (!target_) return Status(StatusCode::kIndexOutOfRange, "no target frame");
  return Decode(target_->jpeg, rgb);
}

bool VisualMemory::HasFrontier(double x, double y) const { return index_.count(KeyOf(x, y)) != 0; }

uint64_t VisualMemory::FrontierImageId(double x, double y) const {
  auto it = index_.find(KeyOf(x, y));
  return it == index_.end() ? 0 : it->second->id;
}

void VisualMemory::Clear() {
  entries_.clear();
  index_.clear();
  target_.reset();
  bytes_ = 0;
}

}  // namespace intentnav::candidates
