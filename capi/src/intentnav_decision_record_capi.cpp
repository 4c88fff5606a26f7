// The C API's view of the last decision: its record, its candidates (with their features,
// probabilities and memory images) and the prompt the selector saw. Everything is read
// from the decision record the navigator publishes, so a getter never waits on selection.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "capi_internal.h"
#include "intentnav/intentnav.h"
#include "intentnav/runtime/navigator.h"
#include "output_buffer.h"

using intentnav::Status;
using intentnav::StatusCode;
using namespace intentnav::capi;

namespace intentnav::capi {

intentnav_candidate ToCandidate(const candidates::Candidate& c) {
  intentnav_candidate v{};
  v.struct_size = sizeof(v);
  v.id = c.id;
  v.type = c.type == policy::CandidateType::kTarget ? INTENTNAV_CANDIDATE_TARGET
                                                    : INTENTNAV_CANDIDATE_FRONTIER;
  v.inside_crop = c.inside_crop ? 1 : 0;
  v.x = c.world.x();
  v.y = c.world.y();
  v.row = c.cell.row;
  v.col = c.cell.col;
  v.pixel_row = c.pixel.row;
  v.pixel_col = c.pixel.col;
  for (int k = 0; k < 3; ++k) v.feature[k] = c.feature[static_cast<std::size_t>(k)];
  v.geodesic = c.geodesic;
  v.frontier_size = c.frontier_size;
  v.trajectory_distance = c.trajectory_distance;
  return v;
}

}  // namespace intentnav::capi

extern "C" {

intentnav_status intentnav_navigator_get_decision(const intentnav_navigator* navigator,
                                                  intentnav_decision_info* info) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (info == nullptr) return Fail(navigator, StatusCode::kNullArgument, "info is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator,
      CheckStructSize(info, offsetof(intentnav_decision_info, candidate_count) + sizeof(uint32_t),
                      "intentnav_decision_info"));
  intentnav::runtime::DecisionRecord rec;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->LastDecision(&rec));
  intentnav_decision_info v{};
  v.trigger = static_cast<int32_t>(rec.trigger);
  v.id = rec.id;
  v.stamp = rec.stamp;
  v.chosen = rec.chosen;
  v.candidate_count = static_cast<uint32_t>(rec.candidates.size());
  CopyOut(info, v);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_candidate_count(const intentnav_navigator* navigator,
                                                         size_t* count) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (count == nullptr) return Fail(navigator, StatusCode::kNullArgument, "count is NULL");
  intentnav::runtime::DecisionRecord rec;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->LastDecision(&rec));
  *count = rec.candidates.size();
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_candidate(const intentnav_navigator* navigator,
                                                   size_t index, intentnav_candidate* candidate) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (candidate == nullptr) return Fail(navigator, StatusCode::kNullArgument, "candidate is NULL");
  INTENTNAV_RECORD_IF_ERROR(
      navigator,
      CheckStructSize(candidate, offsetof(intentnav_candidate, probability) + sizeof(double),
                      "intentnav_candidate"));
  intentnav::runtime::DecisionRecord rec;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->LastDecision(&rec));
  if (index >= rec.candidates.size()) {
    return Fail(navigator, StatusCode::kIndexOutOfRange,
                "candidate index " + std::to_string(index) + " is not below " +
                    std::to_string(rec.candidates.size()));
  }
  intentnav_candidate v = ToCandidate(rec.candidates[index]);
  v.chosen = rec.chosen >= 0 && static_cast<std::size_t>(rec.chosen) == index ? 1 : 0;
  v.probability = index < rec.probabilities.size() ? rec.probabilities[index] : 0.0;
  v.followed = rec.followed >= 0 && static_cast<std::size_t>(rec.followed) == index ? 1 : 0;
  CopyOut(candidate, v);
  return INTENTNAV_OK;
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_candidate_image(const intentnav_navigator* navigator,
                                                         size_t index, uint8_t* rgb,
                                                         size_t capacity, int32_t* width,
                                                         int32_t* height) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  INTENTNAV_RECORD_IF_ERROR(navigator, CheckImageOutput(rgb, capacity, width, height));
  intentnav::runtime::DecisionRecord rec;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->LastDecision(&rec));
  if (index >= rec.candidates.size()) {
    return Fail(navigator, StatusCode::kIndexOutOfRange,
                "candidate index " + std::to_string(index) + " is not below " +
                    std::to_string(rec.candidates.size()));
  }
  cv::Mat image;
  INTENTNAV_RECORD_IF_ERROR(navigator,
                            navigator->nav->CandidateImage(static_cast<int32_t>(index), &image));
  return Record(navigator,
                CopyImageToCaller(image, "candidate image", rgb, capacity, width, height));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_get_prompt(const intentnav_navigator* navigator, char* text,
                                                size_t capacity, size_t* length) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (length == nullptr) return Fail(navigator, StatusCode::kNullArgument, "length is NULL");
  INTENTNAV_RECORD_IF_ERROR(navigator, CheckOutputBuffer(text, capacity, "text"));
  intentnav::runtime::DecisionRecord rec;
  INTENTNAV_RECORD_IF_ERROR(navigator, navigator->nav->LastDecision(&rec));
  const std::string& prompt = rec.prompt.text;
  *length = prompt.size();
  return Record(navigator,
                CopyToCaller(text, capacity, prompt.size() + 1, "bytes of the prompt and its NUL",
                             [&] { std::memcpy(text, prompt.c_str(), prompt.size() + 1); }));
  INTENTNAV_CAPI_END(navigator)
}

}  // extern "C"
