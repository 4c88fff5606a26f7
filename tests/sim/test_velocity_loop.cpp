// The velocity closed loop with an ideal robot (the SDK's WaypointFollower velocity executed
// as commanded) reaches the same nearby plant as the discrete loop, checked against the
// sim's ground truth; a link that lags or errors is handled as the loop documents.
#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "intentnav/config/yaml_config.h"
#include "intentnav/runtime/waypoint_follower.h"
#include "intentnav/sim/closed_loop/velocity_loop.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/world/house.h"

namespace intentnav::sim {
namespace {

const std::string kConfig = std::string(INTENTNAV_CONFIG_DIR) + "/habitat_sim.yaml";
constexpr uint32_t kHouse = 100003;  // episode 1: a plant ~2 m away (see test_closed_loop)

class IdealLink : public RobotLink {
 public:
  explicit IdealLink(runtime::Navigator* nav) : nav_(nav), follower_(nav) {}
  Status Begin(const AgentState&, double) override {
    follower_.Reset();
    return Status::Ok();
  }
  Status Control(const runtime::UpdateResult& u, bool, const AgentState& b, double) override {
    planning::VelocityCommand c;
    INTENTNAV_RETURN_IF_ERROR(follower_.NextVelocity(u, b.position, b.yaw, &c));
    cmd_ = {c.vx, c.vy, c.wz};
    if (follower_.wants_new_decision()) INTENTNAV_RETURN_IF_ERROR(nav_->RequestDecision(true));
    ++controls;
    return Status::Ok();
  }
  Status Advance(double, double, BodyVelocity* v) override {
    *v = cmd_;
    return Status::Ok();
  }
  void Blocked() override { ++blocked; }
  int controls = 0, blocked = 0;

 private:
  runtime::Navigator* nav_;
  runtime::WaypointFollower follower_;
  BodyVelocity cmd_;
};

class FailingLink : public IdealLink {
 public:
  using IdealLink::IdealLink;
  Status Advance(double now, double dt, BodyVelocity* v) override {
    if (now > 1.0) return Status(StatusCode::kIo, "link lost");
    return IdealLink::Advance(now, dt, v);
  }
};

Episode PlantEpisode() {
  std::vector<Episode> eps;
  EXPECT_TRUE(GenerateEpisodes(GenerateHouse(kHouse), 2, 0, EpisodeOptions{}, &eps).ok());
  return eps.at(1);
}

std::unique_ptr<runtime::Navigator> NearestNavigator() {
  runtime::NavigatorOptions o;
  EXPECT_TRUE(config::LoadNavigatorOptionsFile(kConfig, &o).ok());
  o.selection.selector = "nearest";
  std::unique_ptr<runtime::Navigator> nav;
  EXPECT_TRUE(runtime::Navigator::Create(o, &nav).ok());
  return nav;
}

TEST(VelocityLoop, IdealRobotReachesTheNearbyPlant) {
  const Episode e = PlantEpisode();
  auto nav = NearestNavigator();
  std::unique_ptr<HouseWorld> world;
  ASSERT_TRUE(HouseWorld::Create(kHouse, AgentBody{}, &world).ok());
  IdealLink link(nav.get());
  VelocityLoopOptions o;
  o.profile = WheeledMecanumProfile();
  VelocityLoopResult r;
  int frames_seen = 0;
  ASSERT_TRUE(RunVelocityEpisode(nav.get(), world.get(), e, o, &link, &r,
                                 [&](double, const AgentState&, const runtime::UpdateResult&,
                                     const RenderedFrame& f, runtime::Navigator*) {
                                   EXPECT_EQ(f.width, 640);
                                   ++frames_seen;
                                 })
                  .ok());
  EXPECT_TRUE(r.navigator_error.ok()) << r.navigator_error.message();
  EXPECT_EQ(frames_seen, r.frames);
  EXPECT_EQ(r.final_state, runtime::NavState::kStop);
  EXPECT_TRUE(r.target_accepted);
  EXPECT_TRUE(r.metrics.called_stop);
  EXPECT_TRUE(r.metrics.success) << r.metrics.final_view_point_distance << " m from a view point";
  EXPECT_GT(r.metrics.spl, 0.0);
  EXPECT_LT(r.sim_seconds, 120.0);
  // Control ran every tick between frames: 10 per 0.2 s frame at 50 Hz.
  EXPECT_GE(link.controls, (r.frames - 1) * 10);
  // Ground truth: the true end point is within the success distance of a plant's view point.
  const TrajectoryStep& end = r.trajectory.steps.back();
  double best = std::numeric_limits<double>::infinity();
  for (const GoalInstance& g : e.goals) {
    EXPECT_EQ(g.category, "plant");
    for (const Eigen::Vector2d& v : g.view_points)
      best = std::min(best, (v - Eigen::Vector2d(end.x, end.y)).norm());
  }
  EXPECT_LE(best, EpisodeMetricsOptions{}.success_distance);
  EXPECT_NEAR(r.path_length, r.metrics.path_length, 0.2);
}

TEST(VelocityLoop, LinkFailureEndsTheEpisodeAndIsReported) {
  const Episode e = PlantEpisode();
  auto nav = NearestNavigator();
  std::unique_ptr<HouseWorld> world;
  ASSERT_TRUE(HouseWorld::Create(kHouse, AgentBody{}, &world).ok());
  FailingLink link(nav.get());
  VelocityLoopResult r;
  ASSERT_TRUE(RunVelocityEpisode(nav.get(), world.get(), e, {}, &link, &r).ok());
  EXPECT_EQ(r.navigator_error.code(), StatusCode::kIo);
  EXPECT_FALSE(r.metrics.success);
  EXPECT_LE(r.frames, 7);
}

TEST(VelocityLoop, BadInputsAreErrors) {
  const Episode e = PlantEpisode();
  auto nav = NearestNavigator();
  std::unique_ptr<HouseWorld> world;
  ASSERT_TRUE(HouseWorld::Create(kHouse, AgentBody{}, &world).ok());
  IdealLink link(nav.get());
  VelocityLoopResult r;
  EXPECT_EQ(RunVelocityEpisode(nav.get(), world.get(), e, {}, nullptr, &r).code(),
            StatusCode::kNullArgument);
  VelocityLoopOptions o;
  o.control_period = 0.0;
  EXPECT_EQ(RunVelocityEpisode(nav.get(), world.get(), e, o, &link, &r).code(),
            StatusCode::kInvalidArgument);
  o = {};
  o.sensor_period = 0.001;  // faster than the control period
  EXPECT_EQ(ValidateVelocityLoopOptions(o).code(), StatusCode::kInvalidArgument);
  Episode other = e;
  other.house_seed = kHouse + 1;
  EXPECT_EQ(RunVelocityEpisode(nav.get(), world.get(), other, {}, &link, &r).code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace intentnav::sim
