#include "intentnav/policy/selector.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "intentnav/policy/selector_module.h"

namespace intentnav::policy {
namespace {

bool HasTarget(const SelectorInput& in) {
  return !in.candidates.empty() && in.candidates.back().type == CandidateType::kTarget;
}

void OneHot(std::size_t n, std::size_t k, std::vector<double>* p) {
  p->assign(n, 0.0);
  (*p)[k] = 1.0;
}

// Index of the frontier minimising cost(c); frontiers are all but a trailing target.
template <typename Cost>
std::size_t ArgminFrontier(const SelectorInput& in, Cost cost) {
  const std::size_t n = in.candidates.size() - (HasTarget(in) ? 1 : 0);
  std::size_t best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double c = cost(in.candidates[i]);
    if (c < best_cost) {  // ties keep the earlier (larger) frontier
      best_cost = c;
      best = i;
    }
  }
  return best;
}

class RandomSelector final : public Selector {
 public:
  const char* name() const override { return "random"; }
  Status Select(const SelectorInput& in, std::vector<double>* p) override {
    INTENTNAV_RETURN_IF_ERROR(ValidateSelectorInput(in));
    const std::size_t n = in.candidates.size();
    if (HasTarget(in)) {
      OneHot(n, n - 1, p);
    } else {
      p->assign(n, 1.0 / static_cast<double>(n));
    }
    return Status::Ok();
  }
};

class NearestSelector final : public Selector {
 public:
  const char* name() const override { return "nearest"; }
  Status Select(const SelectorInput& in, std::vector<double>* p) override {
    INTENTNAV_RETURN_IF_ERROR(ValidateSelectorInput(in));
    const std::size_t n = in.candidates.size();
    if (HasTarget(in) || n == 0) {
      OneHot(n, n - 1, p);
      return Status::Ok();
    }
    OneHot(n,
           ArgminFrontier(in,
                          [&](const SelectorCandidate& c) {
                            return std::isnan(c.geodesic) ? (c.world - in.agent).norm()
                                                          : c.geodesic;
                          }),
           p);
    return Status::Ok();
  }
};

class HeadingSelector final : public Selector {
 public:
  const char* name() const override { return "heading"; }
  Status Select(const SelectorInput& in, std::vector<double>* p) override {
    INTENTNAV_RETURN_IF_ERROR(ValidateSelectorInput(in));
    const std::size_t n = in.candidates.size();
    if (HasTarget(in)) {
      OneHot(n, n - 1, p);
      return Status::Ok();
    }
    OneHot(n,
           ArgminFrontier(in,
                          [](const SelectorCandidate& c) {
                            return std::fabs(std::atan2(c.feature[1], c.feature[2]));
                          }),
           p);
    return Status::Ok();
  }
};

}  // namespace

Status MakeSelector(const std::string& name, uint32_t seed, const std::string& model_dir,
                    std::unique_ptr<Selector>* out) {
  return MakeSelector(name, seed, model_dir, std::string(), out);
}

Status MakeSelector(const std::string& name, uint32_t seed, const std::string& model_dir,
                    const std::string& module_options, std::unique_ptr<Selector>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "selector output is NULL");
  if (name == "random") {
    *out = std::make_unique<RandomSelector>();
  } else if (name == "nearest") {
    *out = std::make_unique<NearestSelector>();
  } else if (name == "heading") {
    *out = std::make_unique<HeadingSelector>();
  } else {
    // Everything else is a module (the learned selector, a VLM client, a vendor's own),
    // loaded on first use.
    return MakeModuleSelector(name, model_dir, seed, module_options, out);
  }
  return Status::Ok();
}

Status MakeSelector(const std::string& name, uint32_t seed, std::unique_ptr<Selector>* out) {
  return MakeSelector(name, seed, std::string(), out);
}

Status Decide(const std::vector<double>& p, std::mt19937* rng, int* index) {
  if (rng == nullptr || index == nullptr)
    return Status(StatusCode::kNullArgument, "rng or index is NULL");
  if (p.empty()) return Status(StatusCode::kInvalidArgument, "no probabilities");
  double sum = 0.0;
  for (double v : p) {
    if (!std::isfinite(v)) return Status(StatusCode::kNonFinite, "probability is not finite");
    if (v < 0.0) return Status(StatusCode::kInvalidArgument, "negative probability");
    sum += v;
  }
  if (std::fabs(sum - 1.0) > 1e-6)
    return Status(StatusCode::kInvalidArgument, "probabilities do not sum to 1");
  // Portable draw in [0, 1) from one raw 32-bit output.
  const double u = static_cast<double>((*rng)()) / 4294967296.0;
  double acc = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    acc += p[i];
    if (u < acc) {
      *index = static_cast<int>(i);
      return Status::Ok();
    }
  }
  // Rounding left u above the last partial sum: take the last candidate with mass.
  for (std::size_t i = p.size(); i-- > 0;) {
    if (p[i] > 0.0) {
      *index = static_cast<int>(i);
      return Status::Ok();
    }
  }
  return Status(StatusCode::kInternal, "no probability mass");
}

}  // namespace intentnav::policy
