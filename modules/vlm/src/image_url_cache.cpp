#include "intentnav/vlm/image_url_cache.h"

namespace intentnav::vlm {

bool ImageUrlCache::Contains(uint64_t id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return index_.count(id) != 0;
}

bool ImageUrlCache::Find(uint64_t id, std::string* url) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = index_.find(id);
  if (it == index_.end()) return false;
  lru_.splice(lru_.begin(), lru_, it->second);
  *url = it->second->second;
  return true;
}

void ImageUrlCache::Insert(uint64_t id, std::string url) {
  if (capacity_ == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = index_.find(id);
  if (it != index_.end()) {
    it->second->second = std::move(url);
    lru_.splice(lru_.begin(), lru_, it->second);
    return;
  }
  lru_.emplace_front(id, std::move(url));
  index_[id] = lru_.begin();
  while (lru_.size() > capacity_) {
    index_.erase(lru_.back().first);
    lru_.pop_back();
  }
}

std::size_t ImageUrlCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lru_.size();
}

}  // namespace intentnav::vlm
