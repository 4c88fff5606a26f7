// The VLM selector as a selector module (intentnav_selector_module.h): the C table
// libintentnav-vlm.so exports. The `vlm:` section of the configuration arrives as
// options_yaml; the C request is turned into a DecisionInput (images wrapped, not copied).
#include <cstddef>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "intentnav/core/log.h"
#include "intentnav/intentnav_selector_module.h"
#include "intentnav/modules/module_glue.h"
#include "intentnav/vlm/vlm_selector.h"

using intentnav::Status;
using intentnav::StatusCode;
namespace vlm = intentnav::vlm;
using intentnav::modules::CandidateAt;
using intentnav::modules::Firewall;
using intentnav::modules::ToC;
using intentnav::modules::Wrap;
using intentnav::modules::WriteMessage;

namespace {

Status ToInput(const intentnav_selector_request& r, vlm::DecisionInput* in) {
  if (r.struct_size < offsetof(intentnav_selector_request, images) + sizeof(r.images)) {
    return Status(StatusCode::kStructSize, "selector request older than this module");
  }
  if (r.candidates == nullptr || r.candidate_stride < sizeof(intentnav_candidate) ||
      r.goal == nullptr || r.prompt == nullptr) {
    return Status(StatusCode::kNullArgument, "selector request without candidates, goal or prompt");
  }
  in->goal = r.goal;
  in->agent_x = r.agent_x;
  in->agent_y = r.agent_y;
  in->agent_yaw = r.agent_yaw;
  in->prompt.assign(r.prompt, r.prompt_length);
  in->bev = Wrap(r.bev);
  in->candidates.resize(r.candidate_count);
  const bool has_ids =
      r.struct_size >= offsetof(intentnav_selector_request, image_ids) + sizeof(r.image_ids);
  for (std::size_t k = 0; k < r.candidate_count; ++k) {
    const intentnav_candidate& c = CandidateAt(r, k);
    vlm::DecisionCandidate& d = in->candidates[k];
    d.target = c.type == INTENTNAV_CANDIDATE_TARGET;
    d.followed = c.followed != 0;
    d.x = c.x;
    d.y = c.y;
    for (int i = 0; i < 3; ++i) d.feature[i] = c.feature[i];
    d.geodesic = c.geodesic;
    d.trajectory_distance = c.trajectory_distance;
    if (r.images != nullptr) d.image = Wrap(r.images[k]);
    if (has_ids && r.image_ids != nullptr) d.image_id = r.image_ids[k];
  }
  return Status::Ok();
}

intentnav_status Create(const intentnav_selector_module_config* config, void** instance,
                        char* message, std::size_t capacity) {
  if (config == nullptr || instance == nullptr) {
    WriteMessage("config or instance is NULL", message, capacity);
    return INTENTNAV_ERROR_NULL_ARGUMENT;
  }
  const bool has_options =
      config->struct_size >=
          offsetof(intentnav_selector_module_config, options_yaml) + sizeof(config->options_yaml) &&
      config->options_yaml != nullptr;
  return Firewall(message, capacity, [&] {
    vlm::VlmOptions options;
    Status st = vlm::ParseVlmOptions(has_options ? config->options_yaml : "", &options);
    if (!st.ok()) return ToC(st, message, capacity);
    // This module's own copy of the log (hidden symbols): the host's level does not reach it.
    intentnav::SetLogSink(intentnav::LogSink(), options.log_level);
    std::unique_ptr<vlm::VlmSelector> selector;
    st = vlm::VlmSelector::Create(options, &selector);
    if (!st.ok()) return ToC(st, message, capacity);
    *instance = selector.release();
    return INTENTNAV_OK;
  });
}

void Destroy(void* instance) {
  auto* selector = static_cast<vlm::VlmSelector*>(instance);
  if (selector != nullptr && intentnav::LogEnabled(intentnav::LogLevel::kInfo))
    intentnav::Log(intentnav::LogLevel::kInfo, selector->Summary());
  delete selector;
}

int32_t WantsImages(void* /*instance*/) { return 1; }

// A server keeps no state between requests, so every decision sends its frames; a frame
// whose data URL is cached needs no pixels.
int32_t NeedsImage(void* instance, uint64_t image_id) {
  return static_cast<vlm::VlmSelector*>(instance)->NeedsImage(image_id) ? 1 : 0;
}

intentnav_status Select(void* instance, const intentnav_selector_request* request,
                        double* probabilities, char* message, std::size_t capacity) {
  if (instance == nullptr || request == nullptr || probabilities == nullptr) {
    WriteMessage("instance, request or probabilities is NULL", message, capacity);
    return INTENTNAV_ERROR_NULL_ARGUMENT;
  }
  return Firewall(message, capacity, [&] {
    vlm::DecisionInput in;
    Status st = ToInput(*request, &in);
    if (!st.ok()) return ToC(st, message, capacity);
    std::vector<double> p;
    st = static_cast<vlm::VlmSelector*>(instance)->Select(in, &p);
    if (!st.ok()) return ToC(st, message, capacity);
    std::memcpy(probabilities, p.data(), p.size() * sizeof(double));
    return INTENTNAV_OK;
  });
}

// The latest answered decision's stages (Select and this run on the worker thread).
int32_t LastTiming(void* instance, intentnav_selector_module_timing* timing) {
  if (instance == nullptr || timing == nullptr) return 0;
  const vlm::StageSeconds s = static_cast<vlm::VlmSelector*>(instance)->last_stages();
  if (!s.valid) return 0;
  timing->encode_s = s.encode;
  timing->transport_s = s.transport;
  timing->parse_s = s.parse;
  return 1;
}

constexpr intentnav_selector_module kModule = {
    sizeof(intentnav_selector_module),
    INTENTNAV_SELECTOR_MODULE_ABI_VERSION,
    "vlm",
    INTENTNAV_VLM_MODULE_VERSION,
    &Create,
    &Destroy,
    &WantsImages,
    &NeedsImage,
    &Select,
    &LastTiming,
};

}  // namespace

extern "C" INTENTNAV_API const intentnav_selector_module* intentnav_selector_module_entry(
    uint32_t host_abi_version) {
  return host_abi_version == INTENTNAV_SELECTOR_MODULE_ABI_VERSION ? &kModule : nullptr;
}
