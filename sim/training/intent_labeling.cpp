#include "intentnav/sim/training/intent_labeling.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <list>
#include <memory>
#include <mutex>
#include <random>
#include <thread>
#include <utility>

#include "intentnav/candidates/candidate_set.h"
#include "intentnav/map/depth_image.h"
#include "intentnav/policy/selector.h"
#include "intentnav/sim/closed_loop/sensor_feed.h"

namespace intentnav::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// Distance of world point p in `field`, p snapped: a frontier sits at the edge of unknown
// space, often on a cell the agent disc does not fit, so the smallest distance over the cells
// within `radius` plus the offset to that cell is used.
double SnappedDistance(const planning::GeodesicField& field, const Eigen::Vector2d& p,
                       double radius) {
  const double r = field.resolution();
  const int k = static_cast<int>(std::ceil(radius / r));
  double best = field.DistanceAt(p.x(), p.y());
  for (int dy = -k; dy <= k; ++dy) {
    for (int dx = -k; dx <= k; ++dx) {
      const double off = std::hypot(dx * r, dy * r);
      if (off > radius || (dx == 0 && dy == 0)) continue;
      const double d = field.DistanceAt(p.x() + dx * r, p.y() + dy * r);
      if (d + off < best) best = d + off;
    }
  }
  return best;
}

// Fields from future frontier sets, computed on demand and shared by the samples of one
// episode (their pivots overlap).
class FieldCache {
 public:
  FieldCache(const WorldGrid* grid, std::size_t capacity) : grid_(grid), capacity_(capacity) {}

  // Field from `sources` (an empty set gives an all-inf field); `key` identifies the set.
  Status Get(int64_t key, const std::vector<Eigen::Vector2d>& sources,
             const planning::GeodesicField** out) {
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->first != key) continue;
      entries_.splice(entries_.begin(), entries_, it);
      *out = entries_.front().second.get();
      return Status::Ok();
    }
    auto field = std::make_unique<planning::GeodesicField>(planning::NoCornerCutting());
    std::vector<map::CellIndex> cells;
    const map::CellRect& w = grid_->navigable.window;
    const double r = grid_->navigable.resolution;
    for (const Eigen::Vector2d& s : sources) {
      // The nearest navigable cell within the snap radius seeds the field for this frontier.
      const map::CellIndex c{static_cast<int32_t>(std::floor(-s.y() / r)),
                             static_cast<int32_t>(std::floor(s.x() / r))};
      const int k = static_cast<int>(std::ceil(snap_radius_ / r));
      double best = kInf;
      map::CellIndex pick{};
      for (int dr = -k; dr <= k; ++dr) {
        for (int dc = -k; dc <= k; ++dc) {
          const map::CellIndex q{c.row + dr, c.col + dc};
          if (q.row < w.row0 || q.col < w.col0 || q.row >= w.row0 + w.rows ||
              q.col >= w.col0 + w.cols)
            continue;
          const std::size_t idx = static_cast<std::size_t>(q.row - w.row0) * w.cols +
                                  static_cast<std::size_t>(q.col - w.col0);
          if (grid_->navigable.cells[idx] == 0) continue;
          const double d = std::hypot(dr, dc);
          if (d <= k && d < best) {
            best = d;
            pick = q;
          }
        }
      }
      if (std::isfinite(best)) cells.push_back(pick);
    }
    if (cells.empty()) {
      *out = nullptr;  // no reachable source: every distance is inf
      return Status::Ok();
    }
    INTENTNAV_RETURN_IF_ERROR(field->Compute(grid_->navigable, cells));
    entries_.emplace_front(key, std::move(field));
    if (entries_.size() > capacity_) entries_.pop_back();
    *out = entries_.front().second.get();
    return Status::Ok();
  }

  void set_snap_radius(double r) { snap_radius_ = r; }

 private:
  const WorldGrid* grid_;
  std::size_t capacity_;
  double snap_radius_ = 0.5;
  std::list<std::pair<int64_t, std::unique_ptr<planning::GeodesicField>>> entries_;
};

double FieldDistance(const planning::GeodesicField* field, const Eigen::Vector2d& p,
                     double radius) {
  return field == nullptr ? kInf : SnappedDistance(*field, p, radius);
}

bool IsTargetStep(const std::vector<candidates::Candidate>& c) {
  return !c.empty() && c.back().type == policy::CandidateType::kTarget;
}

// The frontier nearest the recorded waypoint, within the navigator's followed radius; -1 when
// nothing was recorded or no frontier is that near (the waypoint was the target, or the
// frontier it was born from has moved on).
int32_t IntentLabel(const std::vector<candidates::Candidate>& c,
                    const std::optional<Eigen::Vector2d>& intent) {
  return intent ? candidates::NearestFrontierWithin(c, *intent, policy::kFollowedRadius) : -1;
}

int32_t FrontierCount(const std::vector<candidates::Candidate>& c) {
  return static_cast<int32_t>(c.size()) - (IsTargetStep(c) ? 1 : 0);
}

// Path from the agent to p: steepest descent on the agent's field from p's snapped cell.
std::vector<Eigen::Vector2d> DescendPath(const planning::GeodesicField& field,
                                         const Eigen::Vector2d& p, double radius) {
  std::vector<Eigen::Vector2d> path;
  const double r = field.resolution();
  const map::CellRect& w = field.window();
  const auto dist = [&](int32_t row, int32_t col) {
    if (row < w.row0 || col < w.col0 || row >= w.row0 + w.rows || col >= w.col0 + w.cols)
      return kInf;
    return field.distances()[static_cast<std::size_t>(row - w.row0) * w.cols +
                             static_cast<std::size_t>(col - w.col0)];
  };
  int32_t row = static_cast<int32_t>(std::floor(-p.y() / r));
  int32_t col = static_cast<int32_t>(std::floor(p.x() / r));
  const int k = static_cast<int>(std::ceil(radius / r));
  double best = kInf;
  int32_t br = row, bc = col;
  for (int dr = -k; dr <= k; ++dr) {
    for (int dc = -k; dc <= k; ++dc) {
      if (std::hypot(dr, dc) > k) continue;
      const double d = dist(row + dr, col + dc) + std::hypot(dr, dc) * r;
      if (d < best) {
        best = d;
        br = row + dr;
        bc = col + dc;
      }
    }
  }
  if (!std::isfinite(best)) return path;
  row = br;
  col = bc;
  for (int guard = 0; guard < w.rows * 2 + w.cols * 2 + 4; ++guard) {
    path.emplace_back((col + 0.5) * r, -(row + 0.5) * r);
    const double here = dist(row, col);
    if (here <= 0.0) break;
    double next = here;
    int32_t nr = row, nc = col;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const double d = dist(row + dr, col + dc);
        if (d < next) {
          next = d;
          nr = row + dr;
          nc = col + dc;
        }
      }
    }
    if (nr == row && nc == col) break;
    row = nr;
    col = nc;
  }
  return path;
}

Status FutureTrajectoryImpl(const WorldGrid& grid, const LabelingStep& s,
                            const IntentLabelingOptions& o, int32_t* label) {
  const int32_t n = FrontierCount(s.candidates);
  planning::GeodesicField from_agent(planning::NoCornerCutting());
  INTENTNAV_RETURN_IF_ERROR(from_agent.ComputeFromWorld(grid.navigable, {s.agent}));
  double best = kInf;
  int32_t pick = -1;
  for (int32_t i = 0; i < n; ++i) {
    const std::vector<Eigen::Vector2d> path =
        DescendPath(from_agent, s.candidates[static_cast<std::size_t>(i)].world, o.snap_radius);
    if (path.empty()) continue;
    double sum = 0.0;
    for (const Eigen::Vector2d& p : s.positions) {
      double m = kInf;
      for (const Eigen::Vector2d& q : path) m = std::min(m, (p - q).squaredNorm());
      sum += std::sqrt(m);
    }
    const double chamfer = sum / static_cast<double>(std::max<std::size_t>(1, s.positions.size()));
    if (chamfer < best) {
      best = chamfer;
      pick = i;
    }
  }
  *label = pick >= 0 ? pick : PoseHeadingLabel(s);  // no path at all: the heading is all we know
  return Status::Ok();
}

Status FrontierCollapseImpl(const WorldGrid& grid, const LabelingStep& s,
                            const IntentLabelingOptions& o, FieldCache* cache, int64_t key_base,
                            int32_t* label, bool* fallback, int32_t* pivot) {
  *fallback = false;
  const int32_t last = static_cast<int32_t>(s.future_frontiers.size()) - 1;
  int32_t t = 0, m = 0;
  while (m < o.forward_moves && t < last) {
    ++t;
    if (s.forward[static_cast<std::size_t>(t - 1)]) ++m;
  }
  const std::vector<Eigen::Vector2d>& now = s.future_frontiers[0];
  const auto changed = [&](int32_t k, bool* out) -> Status {
    const planning::GeodesicField* f = nullptr;
    INTENTNAV_RETURN_IF_ERROR(cache->Get(key_base + k, s.future_frontiers[k], &f));
    *out = false;
    for (const Eigen::Vector2d& p : now) {
      if (FieldDistance(f, p, o.snap_radius) > o.sigma_evo) {
        *out = true;
        break;
      }
    }
    return Status::Ok();
  };
  for (;;) {
    bool c = false;
    INTENTNAV_RETURN_IF_ERROR(changed(t, &c));
    if (c || t >= last) break;
    ++t;
  }
  if (pivot) *pivot = t;
  const planning::GeodesicField* f = nullptr;
  INTENTNAV_RETURN_IF_ERROR(cache->Get(key_base + t, s.future_frontiers[t], &f));
  const int32_t n = FrontierCount(s.candidates);
  double best = -1.0;
  int32_t pick = -1;
  for (int32_t i = 0; i < n; ++i) {
    const double d =
        FieldDistance(f, s.candidates[static_cast<std::size_t>(i)].world, o.snap_radius);
    // A frontier no future frontier can reach has collapsed for good: the most inconsistent.
    const double score = std::isfinite(d) ? d : 1e9;
    if (score > best) {
      best = score;
      pick = i;
    }
  }
  // Degenerate: nothing reachable at all (no future frontier left) or no real collapse.
  if (pick < 0 || f == nullptr || best < o.collapse_threshold) {
    *fallback = true;
    return FutureTrajectoryImpl(grid, s, o, label);
  }
  *label = pick;
  return Status::Ok();
}

// Stands in for the policy while replaying: records what the selector would see.
class RecordingSelector final : public policy::Selector {
 public:
  struct Seen {
    std::vector<uint64_t> ids;
    std::vector<cv::Mat> images;
  };
  const char* name() const override { return "recorder"; }
  bool wants_images() const override { return true; }
  explicit RecordingSelector(double delay) : delay_(delay) {}
  Status Select(const policy::SelectorInput& in, std::vector<double>* p) override {
    if (delay_ > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(delay_));
    {
      std::lock_guard<std::mutex> lock(mu_);
      seen_.ids = in.image_ids;
      seen_.images = in.images;
    }
    // Nearest frontier (the target when offered) keeps the navigator's own state sane.
    p->assign(in.candidates.size(), 0.0);
    (*p)[in.candidates.size() - 1] = 1.0;
    if (in.candidates.back().type != policy::CandidateType::kTarget) {
      std::size_t best = 0;
      for (std::size_t i = 1; i < in.candidates.size(); ++i)
        if (in.candidates[i].feature[0] < in.candidates[best].feature[0]) best = i;
      p->assign(in.candidates.size(), 0.0);
      (*p)[best] = 1.0;
    }
    return Status::Ok();
  }
  Seen Take() {
    std::lock_guard<std::mutex> lock(mu_);
    return std::move(seen_);
  }

 private:
  const double delay_;  // s
  std::mutex mu_;
  Seen seen_;
};

}  // namespace

Status ValidateIntentLabelingOptions(const IntentLabelingOptions& o) {
  if (o.forward_moves < 0 || o.forward_moves > 100)
    return Status(StatusCode::kInvalidArgument, "forward_moves (K) must be in [0, 100]");
  if (!(o.sigma_evo > 0.0 && o.sigma_evo < 50.0))
    return Status(StatusCode::kInvalidArgument, "sigma_evo must be in (0, 50) m");
  if (!(o.collapse_threshold >= 0.0 && o.collapse_threshold < 50.0))
    return Status(StatusCode::kInvalidArgument, "collapse_threshold must be in [0, 50) m");
  if (o.every < 1 || o.every > 1000)
    return Status(StatusCode::kInvalidArgument, "every must be in [1, 1000]");
  if (o.sweep_steps < 0 || o.sweep_steps > 36)
    return Status(StatusCode::kInvalidArgument, "sweep_steps must be in [0, 36]");
  if (o.max_steps < 1) return Status(StatusCode::kInvalidArgument, "max_steps must be >= 1");
  if (!(o.snap_radius >= 0.0 && o.snap_radius <= 2.0))
    return Status(StatusCode::kInvalidArgument, "snap_radius must be in [0, 2] m");
  if (o.field_cache < 1) return Status(StatusCode::kInvalidArgument, "field_cache must be >= 1");
  if (!(o.recorder_delay >= 0.0 && o.recorder_delay <= 1.0))
    return Status(StatusCode::kInvalidArgument, "recorder_delay must be in [0, 1] s");
  return Status::Ok();
}

int32_t PoseHeadingLabel(const LabelingStep& s) {
  const int32_t n = FrontierCount(s.candidates);
  double best = kInf;
  int32_t pick = n > 0 ? 0 : -1;
  for (int32_t i = 0; i < n; ++i) {
    const Eigen::Vector2d d = s.candidates[static_cast<std::size_t>(i)].world - s.agent;
    if (d.norm() < 1e-9) continue;
    const double a = std::abs(WrapAngle(std::atan2(d.y(), d.x()) - s.yaw));
    if (a < best) {
      best = a;
      pick = i;
    }
  }
  return pick;
}

static Status CheckStep(const LabelingStep& s) {
  if (FrontierCount(s.candidates) < 1)
    return Status(StatusCode::kInvalidArgument, "a labelling step needs at least one frontier");
  if (s.positions.empty() || s.future_frontiers.size() != s.positions.size() ||
      s.forward.size() + 1 < s.positions.size())
    return Status(StatusCode::kSizeMismatch,
                  "positions, forward flags and future frontier sets do not match");
  return Status::Ok();
}

Status FutureTrajectoryLabel(const WorldGrid& grid, const LabelingStep& s,
                             const IntentLabelingOptions& o, int32_t* label) {
  if (label == nullptr) return Status(StatusCode::kNullArgument, "label output is NULL");
  INTENTNAV_RETURN_IF_ERROR(ValidateIntentLabelingOptions(o));
  INTENTNAV_RETURN_IF_ERROR(CheckStep(s));
  return FutureTrajectoryImpl(grid, s, o, label);
}

Status FrontierCollapseLabel(const WorldGrid& grid, const LabelingStep& s,
                             const IntentLabelingOptions& o, int32_t* label, bool* fallback,
                             int32_t* pivot) {
  if (label == nullptr || fallback == nullptr)
    return Status(StatusCode::kNullArgument, "label or fallback output is NULL");
  INTENTNAV_RETURN_IF_ERROR(ValidateIntentLabelingOptions(o));
  INTENTNAV_RETURN_IF_ERROR(CheckStep(s));
  FieldCache cache(&grid, static_cast<std::size_t>(o.field_cache));
  cache.set_snap_radius(o.snap_radius);
  return FrontierCollapseImpl(grid, s, o, &cache, 0, label, fallback, pivot);
}

Status LabelDemonstration(const RecordedEpisode& demo, const Episode& episode, HouseWorld* world,
                          const runtime::NavigatorOptions& nav_options,
                          const ClosedLoopOptions& loop, const IntentLabelingOptions& o,
                          LabeledEpisode* out) {
  if (world == nullptr || out == nullptr)
    return Status(StatusCode::kNullArgument, "world or output is NULL");
  INTENTNAV_RETURN_IF_ERROR(ValidateIntentLabelingOptions(o));
  INTENTNAV_RETURN_IF_ERROR(ValidateClosedLoopOptions(loop));
  if (world->seed() != episode.house_seed)
    return Status(
        StatusCode::kInvalidArgument,
        "episode " + episode.episode_id + " is not in house " + std::to_string(world->seed()));
  if (demo.episode_id != episode.episode_id)
    return Status(
        StatusCode::kInvalidArgument,
        "demonstration " + demo.episode_id + " does not belong to episode " + episode.episode_id);
  if (demo.steps.empty())
    return Status(StatusCode::kInvalidArgument, "demonstration " + demo.episode_id + " is empty");
  LabeledEpisode res;
  res.episode_id = demo.episode_id;
  const WorldGrid& grid = world->grid();

  // Episode filters: success at the final step, length, and replay consistency.
  EpisodeMetrics score;
  INTENTNAV_RETURN_IF_ERROR(ScoreEpisode(grid, episode, demo, &score));
  const auto drop = [&](const std::string& why) {
    res.dropped = why;
    *out = std::move(res);
    return Status::Ok();
  };
  if (!score.success) return drop("unsuccessful");
  if (static_cast<int32_t>(demo.steps.size()) - 1 > o.max_steps) return drop("too long");
  const Agent agent(&grid, loop.actions);
  std::vector<Action> actions;
  std::vector<std::optional<Eigen::Vector2d>> intents;  // per action, when recorded
  AgentState s = demo.steps[0].state;
  for (std::size_t i = 1; i < demo.steps.size(); ++i) {
    const Action a = demo.steps[i].action;
    if (a == Action::kStop) break;
    // The camera stays level (paper appendix F): looking up or down is not replayed.
    if (a == Action::kLookUp || a == Action::kLookDown) continue;
    if (a != Action::kMoveForward && a != Action::kTurnLeft && a != Action::kTurnRight)
      return drop(std::string("unsupported action ") + ActionName(a));
    AgentState next = s;
    INTENTNAV_RETURN_IF_ERROR(agent.Step(a, &next));
    const AgentState& rec = demo.steps[i].state;
    if ((next.position - rec.position).norm() > 1e-3 ||
        std::abs(WrapAngle(next.yaw - rec.yaw)) > 1e-3)
      return drop("replay state mismatch at step " + std::to_string(i));
    if (a == Action::kMoveForward && (next.position - s.position).norm() < 1e-9) continue;  // idle
    actions.push_back(a);
    intents.push_back(demo.steps[i].intent);
    s = next;
  }
  // The 12-step panoramic start, turning the way the navigator's own sweep does.
  std::vector<Action> replay(static_cast<std::size_t>(o.sweep_steps), Action::kTurnLeft);
  replay.insert(replay.end(), actions.begin(), actions.end());
  std::vector<std::optional<Eigen::Vector2d>> replay_intents(
      static_cast<std::size_t>(o.sweep_steps));
  replay_intents.insert(replay_intents.end(), intents.begin(), intents.end());

  std::unique_ptr<runtime::Navigator> nav;
  INTENTNAV_RETURN_IF_ERROR(runtime::Navigator::Create(nav_options, &nav));
  auto recorder_owned = std::make_unique<RecordingSelector>(o.recorder_delay);
  RecordingSelector* recorder = recorder_owned.get();
  INTENTNAV_RETURN_IF_ERROR(nav->SetSelector(std::move(recorder_owned)));
  INTENTNAV_RETURN_IF_ERROR(nav->Reset());
  INTENTNAV_RETURN_IF_ERROR(nav->SetGoal(episode.object_category));
  const uint32_t seed = EpisodeSeed(loop.seed, episode.episode_id);
  SensorFeed feed{RenderedFrame{}, {}, std::mt19937(seed), std::mt19937(seed ^ 0x5bd1e995u)};
  const map::PinholeIntrinsics k =
      map::IntrinsicsFromHfov(loop.camera.width, loop.camera.height, loop.camera.hfov);

  std::vector<AgentState> states;
  std::vector<std::vector<Eigen::Vector2d>> frontiers;
  AgentState state = demo.steps[0].state;
  uint64_t last_decision = 0;
  for (std::size_t i = 0; i <= replay.size(); ++i) {
    const double t = static_cast<double>(i) * loop.step_seconds;
    AgentState believed;
    double ms = 0.0;
    INTENTNAV_RETURN_IF_ERROR(FeedSensors(nav.get(), world, loop.camera, k, loop.detector,
                                          loop.depth_noise, loop.pose_noise, state, std::nullopt, t,
                                          &feed, &believed, &ms));
    runtime::UpdateResult u;
    INTENTNAV_RETURN_IF_ERROR(nav->Update(t, &u));
    const int32_t step = static_cast<int32_t>(i);
    const bool sample =
        step >= o.sweep_steps && (step - o.sweep_steps) % o.every == 0 && i < replay.size();
    if (sample) {
      (void)nav->RequestDecision(false);
      INTENTNAV_RETURN_IF_ERROR(nav->Update(t, &u));
    }
    // Twice: when the scheduler's own decision was still in flight at the forced request, the
    // first Update() after the wait applies it and only then starts the forced one. Whether
    // that happened depends on thread timing; waiting a second time makes the recorded
    // decision (and the images the recorder saw) the forced one in either case.
    for (int pass = 0; pass < 2; ++pass) {
      const Status w = nav->WaitForDecision(loop.decision_timeout);
      if (!w.ok() && w.code() != StatusCode::kTimeout) return w;
      INTENTNAV_RETURN_IF_ERROR(nav->Update(t, &u));
    }
    std::vector<frontier::Frontier> fr;
    INTENTNAV_RETURN_IF_ERROR(nav->ExtractFrontiers(&fr));
    std::vector<Eigen::Vector2d> pts;
    for (const frontier::Frontier& f : fr) pts.push_back(f.position);
    states.push_back(state);
    frontiers.push_back(std::move(pts));
    runtime::DecisionRecord rec;
    RecordingSelector::Seen seen = recorder->Take();
    if (sample && nav->LastDecision(&rec).ok() && rec.id != last_decision &&
        seen.ids.size() == rec.candidates.size() && FrontierCount(rec.candidates) >= 1) {
      last_decision = rec.id;
      LabeledSample ls;
      ls.episode_id = episode.episode_id;
      ls.step = step;
      ls.goal = episode.object_category;
      ls.agent = state.position;
      ls.yaw = state.yaw;
      ls.bev = rec.bev.clone();
      ls.prompt = rec.prompt.text;
      ls.candidates = rec.candidates;
      ls.image_ids = seen.ids;
      for (const candidates::Candidate& c : ls.candidates) {
        const int32_t r = world->house().RoomAt(c.world);
        ls.rooms.push_back(r < 0 ? -1 : static_cast<int32_t>(world->house().rooms[r].type));
      }
      ls.intent = replay_intents[i];
      for (std::size_t c = 0; c < seen.ids.size(); ++c) {
        if (seen.ids[c] != 0 && !seen.images[c].empty() && res.images.count(seen.ids[c]) == 0)
          res.images[seen.ids[c]] = seen.images[c];
      }
      res.samples.push_back(std::move(ls));
    }
    if (i == replay.size()) break;
    INTENTNAV_RETURN_IF_ERROR(agent.Step(replay[i], &state));
  }
  res.replay_steps = static_cast<int32_t>(replay.size());

  FieldCache cache(&grid, static_cast<std::size_t>(o.field_cache));
  cache.set_snap_radius(o.snap_radius);
  for (LabeledSample& ls : res.samples) {
    if (IsTargetStep(ls.candidates)) {
      ls.target_step = true;
      ls.labels.fill(static_cast<int32_t>(ls.candidates.size()) - 1);
      continue;
    }
    ls.intent_label = IntentLabel(ls.candidates, ls.intent);
    LabelingStep st;
    st.agent = ls.agent;
    st.yaw = ls.yaw;
    st.candidates = ls.candidates;
    for (std::size_t j = static_cast<std::size_t>(ls.step); j < states.size(); ++j) {
      st.positions.push_back(states[j].position);
      st.future_frontiers.push_back(frontiers[j]);
      if (j < replay.size()) st.forward.push_back(replay[j] == Action::kMoveForward);
    }
    ls.labels[0] = PoseHeadingLabel(st);
    INTENTNAV_RETURN_IF_ERROR(FutureTrajectoryImpl(grid, st, o, &ls.labels[1]));
    INTENTNAV_RETURN_IF_ERROR(
        FrontierCollapseImpl(grid, st, o, &cache, ls.step, &ls.labels[2], &ls.fallback, nullptr));
  }
  *out = std::move(res);
  return Status::Ok();
}

}  // namespace intentnav::sim
