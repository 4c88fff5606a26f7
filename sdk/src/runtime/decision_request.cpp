#include "intentnav/runtime/decision_request.h"

#include <cmath>

#include "intentnav/core/pose.h"
#include "intentnav/render/bev_renderer.h"

namespace intentnav::runtime {

Status RenderSearchBev(const NavigatorOptions& options, const map::BevMap& map,
                       const std::deque<Eigen::Vector2d>& trajectory,
                       const std::vector<candidates::Candidate>& cands, bool draw_ids,
                       cv::Mat* out) {
  const map::CellRect crop = map.LocalWindow();
  std::vector<uint8_t> flags(crop.area());
  map.ReadFlags(crop, flags.data(), static_cast<std::size_t>(crop.cols));
  render::BevScene scene;
  scene.flags = flags.data();
  scene.size = crop.cols;
  const map::CellIndex a = map.agent_cell();
  scene.agent = {a.row - crop.row0 + 0.5, a.col - crop.col0 + 0.5};
  scene.agent_yaw = YawOf(map.agent_pose());
  scene.camera_hfov = options.camera_hfov;
  scene.camera_yaw_offset = options.camera_mount.yaw;
  scene.trajectory.reserve(trajectory.size());
  const double r = options.map.resolution;
  for (const Eigen::Vector2d& p : trajectory) {
    scene.trajectory.push_back({-p.y() / r - crop.row0, p.x() / r - crop.col0});
  }
  for (const candidates::Candidate& c : cands) {
    if (c.type == policy::CandidateType::kTarget) {
      scene.target = c.pixel;
    } else {
      scene.frontiers.push_back(c.pixel);
    }
  }
  scene.draw_ids = draw_ids;
  render::BevRenderer renderer;
  return renderer.Render(scene, out);
}

Status CandidateImageOf(candidates::VisualMemory* memory, const candidates::Candidate& c,
                        cv::Mat* out) {
  if (c.type == policy::CandidateType::kTarget) return memory->TargetImage(out);
  return memory->FrontierImage(c.world.x(), c.world.y(), out);
}

Status BuildSelectorInput(const DecisionContext& ctx, std::vector<candidates::Candidate> cands,
                          uint64_t id, double now, Trigger trigger, policy::SelectorInput* input,
                          DecisionRecord* record, LatencyStats* latency) {
  const map::BevMap& map = *ctx.map;
  policy::SelectorInput& si = *input;
  si.goal = *ctx.goal;
  si.agent = map.agent_pose().translation().head<2>();
  si.agent_yaw = YawOf(map.agent_pose());
  policy::PromptInput pin;
  pin.goal = *ctx.goal;
  const map::CellIndex a = map.agent_cell();
  const map::CellRect crop = map.LocalWindow();
  pin.agent_row = a.row - crop.row0;
  pin.agent_col = a.col - crop.col0;
  pin.agent_yaw_deg = si.agent_yaw * 180.0 / M_PI;
  // The frontier nearest the followed waypoint carries the intent over (policy::kFollowedRadius).
  const std::optional<Waypoint>& followed_wp = ctx.followed;
  const int32_t followed_index =
      followed_wp && !followed_wp->is_target
          ? candidates::NearestFrontierWithin(cands, followed_wp->position, policy::kFollowedRadius)
          : -1;
  for (const candidates::Candidate& c : cands) {
    policy::SelectorCandidate sc;
    sc.type = c.type;
    sc.world = c.world;
    sc.feature = c.feature;
    sc.geodesic = c.geodesic;
    sc.trajectory_distance = c.trajectory_distance;
    sc.followed = static_cast<int32_t>(si.candidates.size()) == followed_index;
    si.candidates.push_back(sc);
    policy::PromptCandidate pc;
    pc.type = c.type;
    pc.row = static_cast<int>(std::floor(c.pixel.row));
    pc.col = static_cast<int>(std::floor(c.pixel.col));
    pc.image = c.id;
    pin.candidates.push_back(pc);
  }
  const auto tr = LatencyClock::now();
  INTENTNAV_RETURN_IF_ERROR(
      RenderSearchBev(*ctx.options, map, *ctx.trajectory, cands, false, &si.bev));
  latency->Add(LatencyModule::kRender, MsSince(tr));
  policy::Prompt prompt;
  INTENTNAV_RETURN_IF_ERROR(policy::BuildPrompt(pin, &prompt));
  si.prompt = prompt.text;
  si.images.resize(cands.size());
  si.image_ids.resize(cands.size());
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const candidates::Candidate& c = cands[i];
    si.image_ids[i] = c.type == policy::CandidateType::kTarget
                          ? ctx.memory->TargetImageId()
                          : ctx.memory->FrontierImageId(c.world.x(), c.world.y());
    // A candidate without a memory image (or one the selector has cached) gets an empty Mat.
    if (si.image_ids[i] != 0 && ctx.selector->NeedsImage(si.image_ids[i])) {
      (void)CandidateImageOf(ctx.memory, c, &si.images[i]);
    }
  }
  DecisionRecord rec;
  rec.id = id;
  rec.stamp = now;
  rec.trigger = trigger;
  rec.followed = followed_index;
  rec.candidates = std::move(cands);
  rec.bev = si.bev;
  rec.prompt = std::move(prompt);
  *record = std::move(rec);
  return Status::Ok();
}

}  // namespace intentnav::runtime
