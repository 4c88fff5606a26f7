// The C API's selector plug-in: a vendor's C function behind the policy::Selector
// interface. It runs on the navigator's worker thread; the navigator checks its answer
// like any selector's and falls back when it fails or hangs.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "capi_internal.h"
#include "intentnav/config/echo.h"
#include "intentnav/intentnav.h"
#include "intentnav/policy/selector_request.h"
#include "intentnav/runtime/navigator.h"

using intentnav::Status;
using intentnav::StatusCode;
using namespace intentnav::capi;

namespace {

namespace rt = intentnav::runtime;

// The C selector plug-in behind the policy::Selector interface. Runs on the worker thread.
class CSelector final : public intentnav::policy::Selector {
 public:
  CSelector(const intentnav_selector_plugin& plugin, const rt::Navigator* navigator)
      // The name reaches every selector message: cut and escaped like any echoed input.
      : name_(plugin.name
                  ? intentnav::config::Printable(plugin.name, intentnav::config::kMaxEchoBytes)
                  : "c_plugin"),
        select_(plugin.select),
        user_data_(plugin.user_data),
        wants_images_(plugin.wants_images != 0),
        navigator_(navigator) {}

  const char* name() const override { return name_.c_str(); }
  bool wants_images() const override { return wants_images_; }

  Status Select(const intentnav::policy::SelectorInput& in,
                std::vector<double>* probabilities) override {
    INTENTNAV_RETURN_IF_ERROR(intentnav::policy::ValidateSelectorInput(in));
    const std::size_t n = in.candidates.size();
    // The selector input carries type, position, feature and geodesic; the cell, crop pixel
    // and frontier size come from the decision record, which the navigator publishes before
    // handing the selection to this thread (and which no other decision replaces meanwhile).
    rt::DecisionRecord record;
    const bool has_record = navigator_->LastDecision(&record).ok() &&
                            record.candidates.size() == n && Matches(record, in);
    intentnav::policy::SelectorRequest request(in, wants_images_);
    if (has_record) {
      for (std::size_t i = 0; i < n; ++i) {
        intentnav_candidate& c = request.candidates()[i];
        const intentnav_candidate recorded = ToCandidate(record.candidates[i]);
        // The record adds the cell, crop pixel and frontier size; the rest is the input's.
        c.inside_crop = recorded.inside_crop;
        c.row = recorded.row;
        c.col = recorded.col;
        c.pixel_row = recorded.pixel_row;
        c.pixel_col = recorded.pixel_col;
        c.frontier_size = recorded.frontier_size;
      }
    }
    std::vector<double> p(n, 0.0);
    const intentnav_status st = select_(&request.request(), p.data(), user_data_);
    if (st != INTENTNAV_OK) {
      return Status(StatusCode::kSelectorFailed, "plug-in '" + name_ + "' returned " +
                                                     std::to_string(static_cast<int>(st)) + " (" +
                                                     intentnav_status_name(st) + ")");
    }
    // Non-finite, negative or non-normalised answers go back as they are: the navigator
    // checks every selector's answer and counts them in selector_stats.invalid (an error
    // status here would count them as errors).
    *probabilities = std::move(p);
    return Status::Ok();
  }

 private:
  static bool Matches(const rt::DecisionRecord& record,
                      const intentnav::policy::SelectorInput& in) {
    for (std::size_t i = 0; i < in.candidates.size(); ++i) {
      if (record.candidates[i].world != in.candidates[i].world ||
          record.candidates[i].type != in.candidates[i].type) {
        return false;
      }
    }
    return true;
  }

  std::string name_;
  intentnav_select_fn select_;
  void* user_data_;
  bool wants_images_;
  const rt::Navigator* navigator_;
};

}  // namespace

extern "C" {

intentnav_status intentnav_navigator_set_selector(intentnav_navigator* navigator,
                                                  const intentnav_selector_plugin* plugin) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (plugin == nullptr) return Record(navigator, navigator->nav->SetSelector(nullptr));
  INTENTNAV_RECORD_IF_ERROR(
      navigator,
      CheckStructSize(plugin, offsetof(intentnav_selector_plugin, wants_images) + sizeof(int32_t),
                      "intentnav_selector_plugin"));
  if (plugin->select == nullptr) {
    return Fail(navigator, StatusCode::kNullArgument, "plugin->select is NULL");
  }
  return Record(navigator, navigator->nav->SetSelector(
                               std::make_unique<CSelector>(*plugin, navigator->nav.get())));
  INTENTNAV_CAPI_END(navigator)
}

intentnav_status intentnav_navigator_load_selector(intentnav_navigator* navigator,
                                                   const char* selector) {
  INTENTNAV_REQUIRE_HANDLE(navigator);
  INTENTNAV_CAPI_BEGIN
  if (selector == nullptr) return Fail(navigator, StatusCode::kNullArgument, "selector is NULL");
  const auto& selection = navigator->nav->options().selection;
  std::unique_ptr<intentnav::policy::Selector> made;
  // The configured module's own section goes only to that module.
  const std::string options = selector == selection.selector ? selection.module_options : "";
  INTENTNAV_RECORD_IF_ERROR(
      navigator,
      intentnav::policy::MakeSelector(selector, selection.seed, selection.model, options, &made));
  return Record(navigator, navigator->nav->SetSelector(std::move(made)));
  INTENTNAV_CAPI_END(navigator)
}

}  // extern "C"
