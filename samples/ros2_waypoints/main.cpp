// ros2_waypoints: the SDK as a waypoint source for an external planner (the CMU autonomy
// stack interface). In simulation (the default): synthetic RGB-D -> SDK Navigator -> its
// waypoint on /way_point (geometry_msgs/PointStamped, map frame) -> a simulated external
// local planner on a second DDS participant drives the robot over the world's navigable
// grid and publishes /state_estimation (nav_msgs/Odometry, 50 Hz) -> the SDK's pose;
// STOP at the target -> /vlm_target_reached. Bring-up on a real robot network:
// --listen prints /state_estimation (and any /way_point seen); --publish-test X Y
// publishes one waypoint at 1 Hz and reports the robot's odometry (see README.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "dds_support.h"
#include "intentnav/dds/participant.h"
#include "intentnav/dds/ros2_odometry_subscriber.h"
#include "intentnav/dds/ros2_waypoint_publisher.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/world/house.h"
#include "point_reader.h"
#include "ros2_waypoint_link.h"

namespace {

using namespace intentnav;
constexpr const char* kName = "ros2_waypoints";

struct Args {
  samples::EmbodimentConfig config;
  uint32_t house = 100003;
  int first = 1, count = 1;
  uint32_t domain = 0;
  std::string out_dir = "out/ros2_waypoints";
  double max_seconds = 240.0;
  std::string network_interface;
  bool listen = false;
  std::vector<double> publish_test;
  double duration = 10.0;
  bool sweep = true;
};

int RunSimulation(const Args& a) {
  samples::LoadedEmbodiment emb;
  if (Status s = samples::LoadEmbodiment(a.config, &emb); !s.ok())
    return samples::Fail(kName, "config " + a.config.path, s);
  // /way_point cannot ask the planner to turn: the simulated planner turns in place until
  // the first waypoint arrives (the SDK's panoramic start); --no-sweep turns the sweep off.
  if (!a.sweep) emb.navigator.selection.sweep_angle = 0.0;
  std::unique_ptr<runtime::Navigator> nav;
  if (Status s = runtime::Navigator::Create(emb.navigator, &nav); !s.ok())
    return samples::Fail(kName, "navigator", s);
  std::unique_ptr<sim::HouseWorld> world;
  if (Status s = sim::HouseWorld::Create(a.house, sim::AgentBody{}, &world); !s.ok())
    return samples::Fail(kName, "house", s);
  std::vector<sim::Episode> episodes;
  if (Status s = sim::GenerateEpisodes(world->house(), a.first + a.count, 0, {}, &episodes);
      !s.ok())
    return samples::Fail(kName, "episodes", s);
  sim::VelocityLoopOptions vo;
  vo.profile = sim::WheeledMecanumProfile();
  vo.max_seconds = a.max_seconds;
  vo.camera.mount_height = emb.camera_height;
  samples::Ros2WaypointLinkOptions lo;
  lo.domain = samples::SimDomain(a.domain, kName);
  lo.planner.spin_without_waypoint = a.sweep;
  std::unique_ptr<samples::Ros2WaypointLink> link;
  if (Status s = samples::Ros2WaypointLink::Create(world.get(), vo.profile, lo, &link); !s.ok())
    return samples::Fail(kName, "DDS link", s);
  std::printf(
      "%s: config %s, camera %.2f m, DDS domain %u (loopback); /way_point -> simulated "
      "local planner -> /state_estimation\n",
      kName, a.config.path.c_str(), vo.camera.mount_height, a.domain);
  bool all_reported = true;
  samples::SampleEpisodeHooks hooks;
  hooks.progress = [](const runtime::UpdateResult& u) {
    char text[96];
    std::snprintf(text, sizeof text, "waypoint (%.2f, %.2f)%s", u.waypoint.position.x(),
                  u.waypoint.position.y(), u.waypoint.is_target ? " target" : "");
    return std::string(text);
  };
  hooks.report = [&](const sim::Episode&, const sim::VelocityLoopResult& r) {
    const samples::Ros2WaypointLinkStats st = link->stats();
    if (r.final_state == runtime::NavState::kStop && st.target_reached_received == 0)
      all_reported = false;
    std::printf(
        "     DDS: /way_point %llu published (%llu changes), %llu received by the planner; "
        "/vlm_target_reached %llu published, %llu received; /state_estimation %llu published, "
        "%llu accepted by the SDK (%llu rejected); late deliveries %llu\n"
        "     unreachable waypoints %llu, blocked ticks %d, pose error max %.3f m\n",
        static_cast<unsigned long long>(st.waypoints_published),
        static_cast<unsigned long long>(st.waypoint_changes),
        static_cast<unsigned long long>(st.waypoints_received),
        static_cast<unsigned long long>(st.target_reached_published),
        static_cast<unsigned long long>(st.target_reached_received),
        static_cast<unsigned long long>(st.odometry_published),
        static_cast<unsigned long long>(st.odometry_accepted),
        static_cast<unsigned long long>(st.odometry_rejected),
        static_cast<unsigned long long>(st.late_deliveries),
        static_cast<unsigned long long>(st.unreachable_waypoints), st.blocked_ticks,
        r.max_pose_error);
  };
  int successes = 0, ran = 0;
  if (Status s = samples::RunSampleEpisodes(kName, nav.get(), world.get(), episodes, a.first, vo,
                                            link.get(), a.out_dir, hooks, &successes, &ran);
      !s.ok())
    return samples::Fail(kName, "episodes", s);
  if (!all_reported) {
    std::fprintf(stderr, "%s: /vlm_target_reached did not reach the planner\n", kName);
    return 3;
  }
  return successes == ran && ran > 0 ? 0 : 2;
}

// Real network: --listen (print odometry and any waypoints), --publish-test X Y (publish
// one waypoint at 1 Hz, report odometry and the distance to it). Ctrl-C ends either.
int RunBringUp(const Args& a) {
  dds::DomainOptions d;
  d.domain_id = a.domain;
  if (!a.network_interface.empty()) {
    if (Status s = samples::ResolveNetworkInterface(a.network_interface, &d.network_interface);
        !s.ok())
      return samples::Fail(kName, "--network-interface", s);
  }
  dds::Participant p;
  if (Status s = p.Open(d); !s.ok()) return samples::Fail(kName, "DDS participant", s);
  dds::Ros2OdometrySubscriber odom;
  if (Status s = odom.Open(p); !s.ok()) return samples::Fail(kName, "/state_estimation", s);
  const bool publish = a.publish_test.size() == 2;
  dds::Ros2WaypointPublisher pub;
  samples::PointReader seen;
  if (publish) {
    if (Status s = pub.Open(p); !s.ok()) return samples::Fail(kName, "/way_point", s);
  } else if (Status s = seen.Open(p, "/way_point"); !s.ok()) {
    return samples::Fail(kName, "/way_point reader", s);
  }
  samples::InstallStopHandler();
  std::printf("%s %s: domain %u on %s; %.0f s (Ctrl-C ends)\n", kName,
              publish ? "publish-test" : "listen", a.domain,
              d.network_interface.empty() ? "(Cyclone's choice)" : d.network_interface.c_str(),
              a.duration);
  const auto t0 = std::chrono::system_clock::now();
  const auto steady0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - steady0).count();
  };
  auto ros_now = [&] {
    return std::chrono::duration<double>(
               (t0 + (std::chrono::steady_clock::now() - steady0)).time_since_epoch())
        .count();
  };
  double next = 0.0;
  bool got_odometry = false;
  while (!samples::g_stop_requested && elapsed() < a.duration) {
    const Status ps = odom.Poll();
    if (!ps.ok()) std::printf("  odometry sample rejected: %s\n", ps.message().c_str());
    samples::StampedPoint w;
    if (!publish && seen.TakeNewest(&w) > 0)
      std::printf("  /way_point (%.2f, %.2f, %.2f) frame %s\n", w.x, w.y, w.z, w.frame_id.c_str());
    if (elapsed() >= next) {
      next += 1.0;
      if (publish) {
        if (Status s = pub.PublishWaypoint(a.publish_test[0], a.publish_test[1], 0.0, ros_now());
            !s.ok())
          return samples::Fail(kName, "publish", s);
      }
      dds::PlanarOdometry o;
      if (odom.Latest(&o).ok()) {
        got_odometry = true;
        std::printf(
            "t=%5.1f  /state_estimation stamp %.3f frame %s/%s  (%.2f, %.2f, %.2f) yaw "
            "%.2f  v (%.2f, %.2f) wz %.2f",
            elapsed(), o.stamp, o.frame_id.c_str(), o.child_frame_id.c_str(), o.x, o.y, o.z, o.yaw,
            o.twist.vx, o.twist.vy, o.twist.wz);
        if (publish)
          std::printf("  to waypoint %.2f m",
                      std::hypot(a.publish_test[0] - o.x, a.publish_test[1] - o.y));
        std::printf("\n");
      } else {
        std::printf("t=%5.1f  no /state_estimation yet (%llu received)%s\n", elapsed(),
                    static_cast<unsigned long long>(odom.stats().received),
                    publish ? (pub.waypoint_matched_readers() > 0 ? ", /way_point matched"
                                                                  : ", /way_point unmatched")
                            : "");
      }
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::printf("%s\n", got_odometry ? "odometry received" : "NO odometry received");
  return got_odometry ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ros2_waypoints: the SDK as a /way_point source for an external planner"};
  Args a;
  a.config.path = std::string(INTENTNAV_CONFIG_DIR) + "/habitat_sim.yaml";
  a.config.selector = "nearest";
  app.add_option("--config", a.config.path, "navigator configuration (YAML)");
  app.add_option("--house", a.house, "house seed (simulation)");
  app.add_option("--episode", a.first, "first episode index in the house");
  app.add_option("--episodes", a.count, "number of episodes")->check(CLI::PositiveNumber);
  app.add_option("--selector", a.config.selector, "candidate selector");
  app.add_option("--out", a.out_dir, "folder for the map pictures");
  app.add_option("--max-seconds", a.max_seconds, "sim time limit per episode")
      ->check(CLI::PositiveNumber);
  app.add_flag("!--no-sweep", a.sweep,
               "sim: skip the SDK's panoramic start (by default the simulated planner turns in "
               "place until the first waypoint, the look-around the sweep needs)");
  app.add_option("--domain", a.domain, "DDS domain id (sim: loopback; robot: default 0)")
      ->check(CLI::Range(0u, 232u));
  app.add_option("--network-interface", a.network_interface,
                 "real network: the NIC the ROS 2 graph is on (e.g. eth0)");
  app.add_flag("--listen", a.listen, "real network: print /state_estimation and /way_point");
  app.add_option("--publish-test", a.publish_test,
                 "real network: publish one waypoint X Y (map frame) at 1 Hz, report odometry")
      ->expected(2);
  app.add_option("--duration", a.duration, "listen / publish-test: seconds")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  if (a.listen || !a.publish_test.empty()) return RunBringUp(a);
  if (!a.network_interface.empty()) {
    std::fprintf(stderr,
                 "%s: --network-interface needs --listen or --publish-test X Y (the "
                 "simulation always runs on loopback)\n",
                 kName);
    return 1;
  }
  samples::InstallStopHandler();
  return RunSimulation(a);
}
