// The memory frames' data URLs by frame identity (the request's image_ids, unique for the
// navigator's lifetime), least recently used first out: a frame offered again in a later
// decision is neither decoded by the host (needs_image answers 0) nor encoded again.
// Thread-safe: needs_image runs on the caller's thread while select runs on the worker.
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>

namespace intentnav::vlm {

class ImageUrlCache {
 public:
  explicit ImageUrlCache(std::size_t capacity) : capacity_(capacity) {}

  bool Contains(uint64_t id) const;
  // The URL of `id` (made most recent); false when it is not cached.
  bool Find(uint64_t id, std::string* url);
  // Adds or replaces `id`, dropping the least recently used beyond the capacity.
  void Insert(uint64_t id, std::string url);
  std::size_t size() const;

 private:
  using Entry = std::pair<uint64_t, std::string>;
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::list<Entry> lru_;  // most recent first
  std::unordered_map<uint64_t, std::list<Entry>::iterator> index_;
};

}  // namespace intentnav::vlm
