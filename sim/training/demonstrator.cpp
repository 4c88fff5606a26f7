#include "intentnav/sim/training/demonstrator.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "intentnav/sim/closed_loop/closed_loop.h"

namespace intentnav::sim {
namespace {

// What the selector and the action filter share: the rooms the demonstrator has entered.
struct DemoMemory {
  std::mutex mu;
  std::set<int32_t> entered;
  int32_t current_room = -1;
};

// One episode's demonstrator: what its selector and its look-around filter both know.
struct DemoContext {
  const House* house = nullptr;
  std::string goal;
  DemonstratorOptions o;
  std::shared_ptr<DemoMemory> memory;
};

class HumanLikeSelector final : public policy::Selector {
 public:
  HumanLikeSelector(DemoContext ctx, uint32_t seed) : ctx_(std::move(ctx)), rng_(seed) {}

  const char* name() const override { return "demonstrator"; }

  Status Select(const policy::SelectorInput& in, std::vector<double>* p) override {
    const std::size_t n = in.candidates.size();
    p->assign(n, 0.0);
    if (n == 0) return Status(StatusCode::kInvalidArgument, "no candidates");
    if (in.candidates.back().type == policy::CandidateType::kTarget) {
      (*p)[n - 1] = 1.0;  // a person walks to the object they recognised
      return Status::Ok();
    }
    std::set<int32_t> entered;
    {
      std::lock_guard<std::mutex> lock(ctx_.memory->mu);
      entered = ctx_.memory->entered;  // kept by the look-around filter, which sees every step
    }
    std::vector<double> score(n);
    double best = -1e300;
    for (std::size_t i = 0; i < n; ++i) {
      const policy::SelectorCandidate& c = in.candidates[i];
      const int32_t room = ctx_.house->RoomAt(c.world);
      const int32_t prior =
          room >= 0
              ? ObjectRoomPrior(ctx_.goal, ctx_.house->rooms[static_cast<std::size_t>(room)].type)
              : 0;
      const double d = std::isfinite(c.geodesic) ? c.geodesic : (c.world - in.agent).norm();
      double s = ctx_.o.prior_weight * prior - ctx_.o.distance_weight * d;
      if (room >= 0 && entered.count(room) == 0) s += ctx_.o.unvisited_bonus;
      if (has_last_ && (c.world - last_choice_).norm() < ctx_.o.commit_radius)
        s += ctx_.o.commitment_bonus;
      score[i] = s;
      best = std::max(best, s);
    }
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      score[i] = std::exp((score[i] - best) / ctx_.o.temperature);
      sum += score[i];
    }
    // Drawn here (one-hot output) so the run is deterministic in the episode seed.
    std::uniform_real_distribution<double> u(0.0, sum);
    double r = u(rng_);
    std::size_t pick = n - 1;
    for (std::size_t i = 0; i < n; ++i) {
      r -= score[i];
      if (r <= 0.0) {
        pick = i;
        break;
      }
    }
    (*p)[pick] = 1.0;
    last_choice_ = in.candidates[pick].world;
    has_last_ = true;
    return Status::Ok();
  }

 private:
  DemoContext ctx_;
  std::mt19937 rng_;
  Eigen::Vector2d last_choice_ = Eigen::Vector2d::Zero();
  bool has_last_ = false;
};

// Looks around (a run of left turns) on first entering a promising room.
class LookAround {
 public:
  LookAround(DemoContext ctx, uint32_t seed) : ctx_(std::move(ctx)), rng_(seed) {}

  std::optional<Action> operator()(const AgentState& s, int32_t /*step*/) {
    if (turns_left_ > 0) {
      --turns_left_;
      return Action::kTurnLeft;
    }
    const int32_t room = ctx_.house->RoomAt(s.position);
    bool first_entry = false;
    {
      std::lock_guard<std::mutex> lock(ctx_.memory->mu);
      if (room != ctx_.memory->current_room) {
        ctx_.memory->current_room = room;
        first_entry = room >= 0 && ctx_.memory->entered.insert(room).second;
      }
    }
    if (first_entry && seen_start_) {
      const int32_t prior =
          ObjectRoomPrior(ctx_.goal, ctx_.house->rooms[static_cast<std::size_t>(room)].type);
      if (prior >= 1 && std::bernoulli_distribution(ctx_.o.scan_probability)(rng_) &&
          ctx_.o.scan_turns > 0) {
        turns_left_ = ctx_.o.scan_turns - 1;
        return Action::kTurnLeft;
      }
    }
    seen_start_ = true;  // the start room is not "entered": the search begins there
    return std::nullopt;
  }

 private:
  DemoContext ctx_;
  std::mt19937 rng_;
  int32_t turns_left_ = 0;
  bool seen_start_ = false;
};

}  // namespace

Status ValidateDemonstratorOptions(const DemonstratorOptions& o) {
  const auto nonneg = [](double x) { return std::isfinite(x) && x >= 0.0; };
  if (!nonneg(o.prior_weight) || !nonneg(o.distance_weight) || !nonneg(o.unvisited_bonus) ||
      !nonneg(o.commitment_bonus) || !nonneg(o.commit_radius))
    return Status(StatusCode::kInvalidArgument, "demonstrator weights must be finite and >= 0");
  if (!(o.temperature > 0.0 && std::isfinite(o.temperature)))
    return Status(StatusCode::kInvalidArgument, "demonstrator temperature must be > 0");
  if (!(o.scan_probability >= 0.0 && o.scan_probability <= 1.0))
    return Status(StatusCode::kInvalidArgument, "demonstrator scan_probability must be in [0, 1]");
  if (o.scan_turns < 0 || o.scan_turns > 36)
    return Status(StatusCode::kInvalidArgument, "demonstrator scan_turns must be in [0, 36]");
  return Status::Ok();
}

Status MakeDemonstrator(const House* house, const Episode& episode, const DemonstratorOptions& o,
                        uint32_t seed, EpisodeHooks* hooks) {
  if (house == nullptr || hooks == nullptr)
    return Status(StatusCode::kNullArgument, "house or hooks output is NULL");
  INTENTNAV_RETURN_IF_ERROR(ValidateDemonstratorOptions(o));
  if (house->seed != episode.house_seed)
    return Status(
        StatusCode::kInvalidArgument,
        "episode " + episode.episode_id + " is not in house " + std::to_string(house->seed));
  const DemoContext ctx{house, episode.object_category, o, std::make_shared<DemoMemory>()};
  hooks->selector = std::make_unique<HumanLikeSelector>(ctx, seed);
  auto look = std::make_shared<LookAround>(ctx, seed ^ 0x7f4a7c15u);
  hooks->action_filter = [look](const AgentState& s, int32_t step) { return (*look)(s, step); };
  return Status::Ok();
}

runtime::NavigatorOptions DemonstratorNavigatorOptions(const runtime::NavigatorOptions& base) {
  // The configured start sweep is kept: without it the first decision sees one frame's worth
  // of frontiers and often none reachable; people look around first too.
  return base;
}

}  // namespace intentnav::sim
