// Egocentric visual memory (paper section 3.3, appendix D): the RGB frame in which each
// frontier was first seen ("birth" frame), keyed by the frontier's world position quantised
// to 0.5 m, plus the accepted target's first frame. Frames are downsized and JPEG-compressed,
// and the store is capped in entries and bytes with least-recently-used eviction, so memory
// stays bounded on long runs.
#pragma once

#include <cstdint>
#include <list>
#include <optional>
#include <unordered_map>
#include <vector>

#include <opencv2/core.hpp>

#include "intentnav/core/status.h"

namespace intentnav::candidates {

struct VisualMemoryOptions {
  double key_resolution = 0.5;  // m (paper)
  int32_t stored_width = 224;   // px, frames are resized to this width (aspect kept)
  int32_t jpeg_quality = 85;
  std::size_t max_entries = 512;
  std::size_t max_bytes = 16u << 20;  // compressed bytes, frontier entries and target together
};

struct MemoryKey {
  int32_t ix = 0, iy = 0;
  bool operator==(const MemoryKey& o) const { return ix == o.ix && iy == o.iy; }
};

class VisualMemory {
 public:
  explicit VisualMemory(const VisualMemoryOptions& options = {});

  MemoryKey KeyOf(double x, double y) const;

  // Stores `rgb` (CV_8UC3) as the birth frame of the frontier at (x, y) unless that key
  // already has one (a birth frame is never overwritten). Returns whether it was stored.
  Status RememberFrontier(double x, double y, const cv::Mat& rgb, double stamp,
                          bool* stored = nullptr);
  // The accepted target's first frame; replaced only by Forget/ClearTarget.
  Status RememberTarget(const cv::Mat& rgb, double stamp);
  void ClearTarget();

  // Decoded frame of the frontier at (x, y) (its key); kIndexOutOfRange when absent.
  Status FrontierImage(double x, double y, cv::Mat* rgb);
  Status TargetImage(cv::Mat* rgb) const;
  bool HasFrontier(double x, double y) const;
  // Identity of a stored frame: unique over this memory's lifetime (never reused, not even
  // after Clear), so a consumer can cache what it derived from a frame (a learned selector's
  // embedding) without decoding it again. 0 when there is no frame.
  uint64_t FrontierImageId(double x, double y) const;
  uint64_t TargetImageId() const { return target_ ? target_->id : 0; }

  std::size_t entries() const { return entries_.size(); }
  std::size_t bytes() const { return bytes_; }
  void Clear();

 private:
  struct Entry {
    MemoryKey key;
    std::vector<uint8_t> jpeg;
    double stamp;
    uint64_t id;
  };
  struct KeyHash {
    std::size_t operator()(const MemoryKey& k) const {
      // Unsigned shift: shifting a negative int64 left is undefined behaviour.
      return std::hash<uint64_t>()((static_cast<uint64_t>(static_cast<uint32_t>(k.ix)) << 32) ^
                                   static_cast<uint32_t>(k.iy));
    }
  };
  Status Encode(const cv::Mat& rgb, std::vector<uint8_t>* jpeg) const;
  void Evict();

  VisualMemoryOptions options_;
  std::list<Entry> entries_;  // most recently used first
  std::unordered_map<MemoryKey, std::list<Entry>::iterator, KeyHash> index_;
  std::optional<Entry> target_;
  std::size_t bytes_ = 0;
  uint64_t next_id_ = 1;
};

}  // namespace intentnav::candidates
