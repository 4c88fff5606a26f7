// What every selector module of the project needs at the C boundary of
// intentnav_selector_module.h: messages into the host's buffer, Status to intentnav_status,
// an exception firewall around each entry, and views of the request's candidates and images.
// Header-only and internal to each module (nothing here is exported).
#pragma once

#include <cstddef>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include <opencv2/core.hpp>

#include "intentnav/core/status.h"
#include "intentnav/intentnav_selector_module.h"

namespace intentnav::modules {

inline void WriteMessage(const std::string& text, char* message, std::size_t capacity) {
  if (message == nullptr || capacity == 0) return;
  const std::size_t n = text.size() < capacity - 1 ? text.size() : capacity - 1;
  std::memcpy(message, text.data(), n);
  message[n] = '\0';
}

inline intentnav_status ToC(const Status& s, char* message, std::size_t capacity) {
  if (!s.ok()) WriteMessage(s.message(), message, capacity);
  return static_cast<intentnav_status>(static_cast<int>(s.code()));
}

// Runs `body` so that no exception leaves the module: the table is C.
template <typename Body>
intentnav_status Firewall(char* message, std::size_t capacity, Body&& body) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    WriteMessage("out of memory", message, capacity);
    return INTENTNAV_ERROR_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    WriteMessage(e.what(), message, capacity);
    return INTENTNAV_ERROR_INTERNAL;
  }
}

// A view as a cv::Mat header over the host's pixels (no copy); empty for a NULL view.
inline cv::Mat Wrap(const intentnav_image_view& v) {
  if (v.data == nullptr || v.width <= 0 || v.height <= 0) return cv::Mat();
  return cv::Mat(v.height, v.width, CV_8UC3, const_cast<uint8_t*>(v.data), v.stride_bytes);
}

inline const intentnav_candidate& CandidateAt(const intentnav_selector_request& r, std::size_t k) {
  return *reinterpret_cast<const intentnav_candidate*>(reinterpret_cast<const char*>(r.candidates) +
                                                       k * r.candidate_stride);
}

}  // namespace intentnav::modules
