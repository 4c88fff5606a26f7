#include "intentnav/sim/episodes/episode_runner.h"

#include <cctype>

#include <cmath>
#include <fstream>
#include <memory>
#include <queue>

#include <nlohmann/json.hpp>

namespace intentnav::sim {

const char* ActionName(Action a) {
  switch (a) {
    case Action::kStop:
      return "STOP";
    case Action::kMoveForward:
      return "MOVE_FORWARD";
    case Action::kTurnLeft:
      return "TURN_LEFT";
    case Action::kTurnRight:
      return "TURN_RIGHT";
    case Action::kLookUp:
      return "LOOK_UP";
    case Action::kLookDown:
      return "LOOK_DOWN";
    case Action::kOther:
      return "VELOCITY";
  }
  return "UNKNOWN";
}

namespace {

Status ActionFromName(const std::string& s, Action* a) {
  for (Action c : {Action::kStop, Action::kMoveForward, Action::kTurnLeft, Action::kTurnRight,
                   Action::kLookUp, Action::kLookDown, Action::kOther}) {
    if (s == ActionName(c)) {
      *a = c;
      return Status::Ok();
    }
  }
  return Status(StatusCode::kInvalidArgument, "unknown action '" + s + "'");
}

RecordedEpisode Start(const Episode& e) {
  RecordedEpisode r;
  r.episode_id = e.episode_id;
  r.scene_id = e.scene_id;
  r.object_category = e.object_category;
  r.steps.push_back({Action::kStop, AgentState{e.start_position, e.start_yaw}, std::nullopt});
  return r;
}

}  // namespace

Status GoalField(const WorldGrid& grid, const Episode& episode, planning::GeodesicField* field) {
  std::vector<Eigen::Vector2d> sources;
  for (const GoalInstance& g : episode.goals)
    sources.insert(sources.end(), g.view_points.begin(), g.view_points.end());
  if (sources.empty())
    return Status(StatusCode::kInvalidArgument,
                  "episode " + episode.episode_id + " has no view points");
  planning::GeodesicField computed(planning::NoCornerCutting());
  INTENTNAV_RETURN_IF_ERROR(computed.ComputeFromWorld(grid.navigable, sources));
  *field = std::move(computed);
  return Status::Ok();
}

Status RunDiscreteEpisode(const WorldGrid& grid, const Episode& episode,
                          const DiscretePolicy& policy, RecordedEpisode* out) {
  if (out == nullptr || !policy)
    return Status(StatusCode::kNullArgument, "output or policy is NULL");
  Agent agent(&grid);
  RecordedEpisode rec = Start(episode);
  AgentState state = rec.steps[0].state;
  bool collided = false;
  for (int32_t i = 0; i < episode.max_actions; ++i) {
    const Action a = policy(state, i, collided);
    INTENTNAV_RETURN_IF_ERROR(agent.Step(a, &state, &collided));
    rec.steps.push_back({a, state, std::nullopt});
    if (a == Action::kStop) break;
  }
  *out = std::move(rec);
  return Status::Ok();
}

Status RunContinuousEpisode(const WorldGrid& grid, const Episode& episode,
                            const MotionProfile& profile, double period, int32_t periods,
                            const VelocityPolicy& policy, RecordedEpisode* out) {
  if (out == nullptr || !policy)
    return Status(StatusCode::kNullArgument, "output or policy is NULL");
  if (!(period > 0.0) || periods < 0)
    return Status(StatusCode::kInvalidArgument, "period must be positive");
  Agent agent(&grid);
  RecordedEpisode rec = Start(episode);
  AgentState state = rec.steps[0].state;
  bool collided = false;
  for (int32_t i = 0; i < periods; ++i) {
    const Eigen::Vector3d v = policy(state, i, collided);
    if (!v.allFinite()) break;
    INTENTNAV_RETURN_IF_ERROR(
        agent.StepVelocity(profile, v.x(), v.y(), v.z(), period, &state, &collided));
    rec.steps.push_back({Action::kOther, state, std::nullopt});
  }
  rec.steps.push_back({Action::kStop, state, std::nullopt});
  *out = std::move(rec);
  return Status::Ok();
}

Status PlanDiscreteActions(const WorldGrid& grid, const planning::GeodesicField& field,
                           const AgentState& start, const DiscreteActionSpace& actions,
                           std::vector<Action>* plan) {
  // Hybrid A*: continuous positions, closed set on (cell, heading index); heuristic = the
  // goal field in forward steps. Goal: a view-point cell (field distance 0).
  const planning::GridMask& nav = grid.navigable;
  const map::GridGeometry g(nav.resolution);
  const int n_yaw = static_cast<int>(std::lround(2.0 * M_PI / actions.turn_angle));
  struct Node {
    Eigen::Vector2d p;
    int yaw;
    int32_t parent;
    Action action;
    int32_t cost;
  };
  std::vector<Node> nodes;
  // Closed set at a quarter of the grid cell: coarser keys merge positions a passage may
  // need to tell apart.
  constexpr int kSub = 4;
  const double sub_res = nav.resolution / kSub;
  const int64_t sub_cols = static_cast<int64_t>(nav.window.cols) * kSub;
  std::vector<uint8_t> closed(nav.window.area() * kSub * kSub * n_yaw, 0);
  const Eigen::Vector2d corner = g.WindowCorner(nav.window);  // north-west corner
  auto key = [&](const Eigen::Vector2d& p, int yaw) -> int64_t {
    const int64_t c = static_cast<int64_t>(std::floor((p.x() - corner.x()) / sub_res));
    const int64_t r = static_cast<int64_t>(std::floor((corner.y() - p.y()) / sub_res));
    if (c < 0 || r < 0 || c >= sub_cols || r >= static_cast<int64_t>(nav.window.rows) * kSub)
      return -1;
    return (r * sub_cols + c) * n_yaw + yaw;
  };
  using Entry = std::pair<double, int32_t>;  // f, node
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const auto h = [&](const Eigen::Vector2d& p) {
    return field.DistanceAt(p.x(), p.y()) / actions.forward_step;
  };
  if (!std::isfinite(h(start.position)))
    return Status(StatusCode::kInvalidArgument, "start is not connected to the goal");
  nodes.push_back({start.position, 0, -1, Action::kStop, 0});
  open.push({h(start.position), 0});
  Agent agent(&grid, actions);
  const int32_t kMaxNodes = 4000000;
  while (!open.empty() && static_cast<int32_t>(nodes.size()) < kMaxNodes) {
    const int32_t i = open.top().second;
    open.pop();
    const Node n = nodes[i];
    const int64_t k = key(n.p, n.yaw);
    if (k < 0 || closed[k]) continue;
    closed[k] = 1;
    if (field.DistanceAt(n.p.x(), n.p.y()) <= 1e-9) {
      std::vector<Action> rev{Action::kStop};
      for (int32_t j = i; nodes[j].parent >= 0; j = nodes[j].parent) rev.push_back(nodes[j].action);
      plan->assign(rev.rbegin(), rev.rend());
      return Status::Ok();
    }
    const double yaw = start.yaw + n.yaw * actions.turn_angle;
    const Eigen::Vector2d fwd =
        n.p + actions.forward_step * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    const struct {
      Action a;
      Eigen::Vector2d p;
      int yaw;
    } next[3] = {{Action::kMoveForward, fwd, n.yaw},
                 {Action::kTurnLeft, n.p, (n.yaw + 1) % n_yaw},
                 {Action::kTurnRight, n.p, (n.yaw + n_yaw - 1) % n_yaw}};
    for (const auto& c : next) {
      if (c.a == Action::kMoveForward && !agent.SegmentFree(n.p, c.p)) continue;
      const int64_t ck = key(c.p, c.yaw);
      if (ck < 0 || closed[ck]) continue;
      const double hc = h(c.p);
      if (!std::isfinite(hc)) continue;
      nodes.push_back({c.p, c.yaw, i, c.a, n.cost + 1});
      open.push({n.cost + 1 + hc, static_cast<int32_t>(nodes.size() - 1)});
    }
  }
  return Status(StatusCode::kNotReady, "no action sequence reaches a view point");
}

DiscretePolicy MakeOracleDiscretePolicy(const WorldGrid& grid, const planning::GeodesicField& field,
                                        const DiscreteActionSpace& actions) {
  struct State {
    std::vector<Action> plan;
    std::size_t next = 0;
    bool planned = false;
  };
  auto st = std::make_shared<State>();
  return [&grid, &field, actions, st](const AgentState& s, int32_t, bool collided) {
    // Plan at the start, and again if a move collided (rounding put the agent off the plan).
    if (!st->planned || collided) {
      st->planned = true;
      st->next = 0;
      if (!PlanDiscreteActions(grid, field, s, actions, &st->plan).ok()) st->plan = {Action::kStop};
    }
    return st->next < st->plan.size() ? st->plan[st->next++] : Action::kStop;
  };
}

Trajectory ToTrajectory(const RecordedEpisode& e) {
  Trajectory t;
  for (const RecordedStep& s : e.steps) {
    TrajectoryStep ts;
    ts.x = s.state.position.x();
    ts.y = s.state.position.y();
    ts.yaw = s.state.yaw;
    ts.action = s.action;
    t.steps.push_back(ts);
  }
  return t;
}

Status ScoreEpisode(const WorldGrid& grid, const Episode& episode, const RecordedEpisode& recorded,
                    EpisodeMetrics* metrics) {
  planning::GeodesicField field;
  INTENTNAV_RETURN_IF_ERROR(GoalField(grid, episode, &field));
  std::vector<Eigen::Vector2d> vps;
  for (const GoalInstance& g : episode.goals)
    vps.insert(vps.end(), g.view_points.begin(), g.view_points.end());
  return EvaluateEpisode(ToTrajectory(recorded), vps, field, EpisodeMetricsOptions{}, metrics);
}

Status SaveReferenceReplay(const std::string& path, const std::vector<RecordedEpisode>& episodes) {
  nlohmann::json root;
  root["frame"] = kIntentNavReplayFrame;
  root["episodes"] = nlohmann::json::array();
  for (const RecordedEpisode& e : episodes) {
    nlohmann::json je;
    je["episode_id"] = e.episode_id;
    je["scene_id"] = e.scene_id;
    je["object_category"] = e.object_category;
    je["reference_replay"] = nlohmann::json::array();
    for (const RecordedStep& s : e.steps) {
      nlohmann::json js = {
          {"action", ActionName(s.action)},
          {"agent_state",
           {{"position", {s.state.position.x(), s.state.position.y(), 0.0}},
            {"rotation", {std::cos(0.5 * s.state.yaw), 0.0, 0.0, std::sin(0.5 * s.state.yaw)}}}}};
      if (s.intent) js["intent"] = {s.intent->x(), s.intent->y()};
      je["reference_replay"].push_back(std::move(js));
    }
    root["episodes"].push_back(je);
  }
  std::ofstream out(path);
  if (!out) return Status(StatusCode::kIo, "cannot write '" + path + "'");
  out << root.dump() << "\n";
  return out ? Status::Ok() : Status(StatusCode::kIo, "write to '" + path + "' failed");
}

Status LoadReferenceReplay(const std::string& path, std::vector<RecordedEpisode>* episodes) {
  if (episodes == nullptr) return Status(StatusCode::kNullArgument, "output is NULL");
  std::ifstream in(path);
  if (!in) return Status(StatusCode::kIo, "cannot open '" + path + "'");
  std::vector<RecordedEpisode> loaded;
  try {
    const nlohmann::json root = nlohmann::json::parse(in);
    // Files this SDK writes say so; anything else is Habitat-Web's own convention.
    const bool habitat = root.value("frame", std::string()) != kIntentNavReplayFrame;
    for (const auto& je : root.at("episodes")) {
      RecordedEpisode e;
      e.episode_id = je.at("episode_id").get<std::string>();
      e.scene_id = je.at("scene_id").get<std::string>();
      e.object_category = je.at("object_category").get<std::string>();
      for (const auto& js : je.at("reference_replay")) {
        RecordedStep s;
        std::string action = js.at("action").get<std::string>();
        for (char& c : action) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        INTENTNAV_RETURN_IF_ERROR(ActionFromName(action, &s.action));
        const auto& p = js.at("agent_state").at("position");
        const auto& q = js.at("agent_state").at("rotation");
        if (habitat) {
          // Habitat: y up, the agent looks along -z, quaternions [x, y, z, w]. In the SDK's
          // z-up world x stays, y = -z_habitat, and yaw = pi/2 + the rotation about +y.
          s.state.position = Eigen::Vector2d(p.at(0).get<double>(), -p.at(2).get<double>());
          s.state.yaw = M_PI / 2.0 + 2.0 * std::atan2(q.at(1).get<double>(), q.at(3).get<double>());
          s.state.yaw = std::atan2(std::sin(s.state.yaw), std::cos(s.state.yaw));
        } else {
          s.state.position = Eigen::Vector2d(p.at(0).get<double>(), p.at(1).get<double>());
          s.state.yaw = 2.0 * std::atan2(q.at(3).get<double>(), q.at(0).get<double>());
          if (js.contains("intent")) {
            const auto& w = js.at("intent");
            if (!w.is_array() || w.size() != 2 || !w.at(0).is_number() || !w.at(1).is_number())
              return Status(StatusCode::kInvalidArgument,
                            "reference_replay file '" + path + "', episode " + e.episode_id +
                                ": \"intent\" must be [x, y] in metres");
            const Eigen::Vector2d p2(w.at(0).get<double>(), w.at(1).get<double>());
            if (!p2.allFinite())
              return Status(StatusCode::kNonFinite, "reference_replay file '" + path +
                                                        "', episode " + e.episode_id +
                                                        ": \"intent\" is not finite");
            s.intent = p2;
          }
        }
        e.steps.push_back(s);
      }
      if (e.steps.empty())
        return Status(StatusCode::kInvalidArgument, "episode " + e.episode_id + " has no steps");
      loaded.push_back(std::move(e));
    }
  } catch (const nlohmann::json::exception& ex) {
    return Status(StatusCode::kInvalidArgument,
                  "reference_replay file '" + path + "': " + ex.what());
  }
  *episodes = std::move(loaded);
  return Status::Ok();
}

}  // namespace intentnav::sim
