// The learned selector as a selector module (intentnav_selector_module.h): the C table
// libintentnav-learned.so.1 exports. It turns the C request back into the SelectorInput the
// LearnedSelector was written for (the images are wrapped, not copied), so the module
// decides exactly as the selector did when it was compiled into the core.
#include <cstddef>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "intentnav/intentnav_selector_module.h"
#include "intentnav/learned/learned_selector.h"
#include "intentnav/modules/module_glue.h"

using intentnav::Status;
using intentnav::StatusCode;
namespace policy = intentnav::policy;
using intentnav::modules::CandidateAt;
using intentnav::modules::Firewall;
using intentnav::modules::ToC;
using intentnav::modules::Wrap;
using intentnav::modules::WriteMessage;

namespace {

Status ToInput(const intentnav_selector_request& r, policy::SelectorInput* in) {
  if (r.struct_size < offsetof(intentnav_selector_request, image_ids) + sizeof(r.image_ids)) {
    return Status(StatusCode::kStructSize, "selector request older than this module (0.6)");
  }
  if (r.candidates == nullptr || r.candidate_stride < sizeof(intentnav_candidate) ||
      r.goal == nullptr) {
    return Status(StatusCode::kNullArgument, "selector request without candidates or goal");
  }
  in->goal = r.goal;
  in->agent = {r.agent_x, r.agent_y};
  in->agent_yaw = r.agent_yaw;
  in->prompt.assign(r.prompt != nullptr ? r.prompt : "", r.prompt != nullptr ? r.prompt_length : 0);
  in->bev = Wrap(r.bev);
  const std::size_t n = r.candidate_count;
  in->candidates.resize(n);
  in->images.assign(n, cv::Mat());
  in->image_ids.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const intentnav_candidate& c = CandidateAt(r, k);
    policy::SelectorCandidate& s = in->candidates[k];
    s.type = c.type == INTENTNAV_CANDIDATE_TARGET ? policy::CandidateType::kTarget
                                                  : policy::CandidateType::kFrontier;
    s.world = {c.x, c.y};
    s.feature = {c.feature[0], c.feature[1], c.feature[2]};
    s.geodesic = c.geodesic;
    s.trajectory_distance = c.trajectory_distance;
    s.followed = c.followed != 0;
    if (r.images != nullptr) in->images[k] = Wrap(r.images[k]);
    if (r.image_ids != nullptr) in->image_ids[k] = r.image_ids[k];
  }
  return Status::Ok();
}

intentnav_status Create(const intentnav_selector_module_config* config, void** instance,
                        char* message, std::size_t capacity) {
  if (config == nullptr || instance == nullptr) {
    WriteMessage("config or instance is NULL", message, capacity);
    return INTENTNAV_ERROR_NULL_ARGUMENT;
  }
  // The learned selector has no options of its own: a `learned:` section is a mistake.
  if (config->struct_size >=
          offsetof(intentnav_selector_module_config, options_yaml) + sizeof(config->options_yaml) &&
      config->options_yaml != nullptr) {
    const std::string options(config->options_yaml);
    if (!options.empty() && options != "{}" && options != "~" && options != "null") {
      WriteMessage("the learned selector has no options: remove the 'learned' section", message,
                   capacity);
      return INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY;
    }
  }
  return Firewall(message, capacity, [&] {
    const std::string dir = config->model_dir != nullptr && config->model_dir[0] != '\0'
                                ? std::string(config->model_dir)
                                : policy::DefaultModelDir();
    std::unique_ptr<policy::LearnedSelector> selector;
    const Status st =
        policy::LearnedSelector::Load(dir, policy::LearnedSelectorOptions{}, &selector);
    if (!st.ok()) return ToC(st, message, capacity);
    *instance = selector.release();
    return INTENTNAV_OK;
  });
}

void Destroy(void* instance) { delete static_cast<policy::LearnedSelector*>(instance); }

int32_t WantsImages(void* /*instance*/) { return 1; }

int32_t NeedsImage(void* instance, uint64_t image_id) {
  return static_cast<policy::LearnedSelector*>(instance)->NeedsImage(image_id) ? 1 : 0;
}

intentnav_status Select(void* instance, const intentnav_selector_request* request,
                        double* probabilities, char* message, std::size_t capacity) {
  if (instance == nullptr || request == nullptr || probabilities == nullptr) {
    WriteMessage("instance, request or probabilities is NULL", message, capacity);
    return INTENTNAV_ERROR_NULL_ARGUMENT;
  }
  return Firewall(message, capacity, [&] {
    policy::SelectorInput in;
    Status st = ToInput(*request, &in);
    if (!st.ok()) return ToC(st, message, capacity);
    std::vector<double> p;
    st = static_cast<policy::LearnedSelector*>(instance)->Select(in, &p);
    if (!st.ok()) return ToC(st, message, capacity);
    if (p.size() != request->candidate_count) {
      WriteMessage("model returned a wrong number of probabilities", message, capacity);
      return INTENTNAV_ERROR_INTERNAL;
    }
    std::memcpy(probabilities, p.data(), p.size() * sizeof(double));
    return INTENTNAV_OK;
  });
}

constexpr intentnav_selector_module kModule = {
    sizeof(intentnav_selector_module),
    INTENTNAV_SELECTOR_MODULE_ABI_VERSION,
    "learned",
    INTENTNAV_LEARNED_MODULE_VERSION,
    &Create,
    &Destroy,
    &WantsImages,
    &NeedsImage,
    &Select,
    nullptr,  // last_timing: nothing beyond the selection time to report
};

}  // namespace

extern "C" INTENTNAV_API const intentnav_selector_module* intentnav_selector_module_entry(
    uint32_t host_abi_version) {
  return host_abi_version == INTENTNAV_SELECTOR_MODULE_ABI_VERSION ? &kModule : nullptr;
}
