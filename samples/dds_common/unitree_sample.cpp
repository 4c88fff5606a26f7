#include "unitree_sample.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "dds_support.h"
#include "intentnav/dds/participant.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/world/house.h"
#include "unitree_link.h"

namespace intentnav::samples {
namespace {

struct SimArgs {
  EmbodimentConfig config;
  uint32_t house = 100003;
  int first = 1, count = 1;
  uint32_t domain = 0;
  std::string service = "sport";
  std::string out_dir;
  std::string pose = "slam";
  double max_seconds = 240.0;
  double camera_height = 0.0;  // <= 0: the config's
  bool trace = false;
  sim::AgentBody body;  // the world's collision disc and height
};

struct BringUpArgs {
  std::string network_interface;
  uint32_t domain = 0;
  std::string service = "sport";
  double duration = 5.0;
  double vx = 0.0, vy = 0.0, wz = 0.0;
  bool simulated_peer = false;  // answer with SimulatedUnitreeRobot in this process
};

int RunSimulation(const UnitreeSampleSpec& spec, const SimArgs& a) {
  LoadedEmbodiment emb;
  if (Status s = LoadEmbodiment(a.config, &emb); !s.ok())
    return Fail(spec.name, "config " + a.config.path, s);
  std::unique_ptr<runtime::Navigator> nav;
  if (Status s = runtime::Navigator::Create(emb.navigator, &nav); !s.ok())
    return Fail(spec.name, "navigator", s);
  std::unique_ptr<sim::HouseWorld> world;
  if (Status s = sim::HouseWorld::Create(a.house, a.body, &world); !s.ok())
    return Fail(spec.name, "house", s);
  std::vector<sim::Episode> episodes;
  if (Status s = sim::GenerateEpisodes(world->house(), a.first + a.count, 0, {}, &episodes);
      !s.ok())
    return Fail(spec.name, "episodes", s);

  UnitreeLinkOptions lo;
  lo.flavor = spec.flavor;
  lo.service = a.service;
  lo.domain = SimDomain(a.domain, spec.name);
  lo.streamer.max_vx = spec.profile.max_vx;
  lo.streamer.max_vy = std::max(spec.profile.max_vy, 1e-3);
  lo.streamer.max_wz = spec.profile.max_wz;
  lo.follower.follower.max_speed = std::min(0.5, spec.profile.max_vx);
  lo.follower.follower.max_turn_rate = std::min(1.0, spec.profile.max_wz);
  lo.pose = a.pose == "robot-odometry" ? PoseSource::kRobotOdometry : PoseSource::kSlam;
  std::unique_ptr<UnitreeLink> link;
  if (Status s = UnitreeLink::Create(nav.get(), lo, &link); !s.ok())
    return Fail(spec.name, "DDS link", s);

  sim::VelocityLoopOptions vo;
  vo.profile = spec.profile;
  vo.max_seconds = a.max_seconds;
  vo.camera.mount_height = a.camera_height > 0.0 ? a.camera_height : emb.camera_height;
  std::printf(
      "%s: config %s (robot_radius %.2f m, inflation used %.2f m, footprint %s), camera %.2f m "
      "above the floor, world body r %.2f m h %.2f m, DDS domain %u (loopback), service '%s', "
      "pose from %s\n",
      spec.name, a.config.path.c_str(), emb.config_robot_radius, emb.navigator.map.robot_radius,
      emb.navigator.footprint.shape == planning::FootprintShape::kBox ? "box" : "cylinder",
      vo.camera.mount_height, a.body.radius, a.body.height, a.domain, a.service.c_str(),
      a.pose.c_str());
  SampleEpisodeHooks hooks;
  hooks.frame = [&](double now, const sim::AgentState& truth, const runtime::UpdateResult& u) {
    if (!a.trace) return;
    std::printf(
        "  [%6.2f] %-10s wp %d (%.2f, %.2f)%s dec %llu trig %d cand %d  at (%.2f, %.2f, %.2f)\n",
        now, runtime::NavStateName(u.state), u.has_waypoint ? 1 : 0, u.waypoint.position.x(),
        u.waypoint.position.y(), u.waypoint.is_target ? " target" : "",
        static_cast<unsigned long long>(u.decision), static_cast<int>(u.trigger), u.candidates,
        truth.position.x(), truth.position.y(), truth.yaw);
  };
  hooks.progress = [&](const runtime::UpdateResult&) {
    const dds::SimulatedRobotState rs = link->robot_state();
    char text[128];
    std::snprintf(text, sizeof text, "robot twist vx %.2f vy %.2f wz %.2f", rs.vx, rs.vy, rs.wz);
    return std::string(text);
  };
  hooks.report = [&](const sim::Episode&, const sim::VelocityLoopResult& r) {
    const UnitreeLinkStats st = link->stats();
    std::printf(
        "     DDS: %llu velocity + %llu stop requests sent, robot took %llu (malformed %llu, "
        "unknown api %llu); watchdog stops %llu; send errors %llu; late deliveries %llu "
        "(max wait %.2f ms)\n"
        "     blocked ticks %d, follower collisions %d, replans %d, pose error max %.3f m\n",
        static_cast<unsigned long long>(st.velocity_requests),
        static_cast<unsigned long long>(st.stop_requests),
        static_cast<unsigned long long>(st.robot_requests),
        static_cast<unsigned long long>(st.robot_malformed),
        static_cast<unsigned long long>(st.robot_unknown_api),
        static_cast<unsigned long long>(st.watchdog_stops),
        static_cast<unsigned long long>(st.send_errors),
        static_cast<unsigned long long>(st.late_deliveries), st.max_delivery_wait_ms,
        st.blocked_ticks, st.follower_collisions, st.follower_replans, r.max_pose_error);
  };
  int successes = 0, ran = 0;
  if (Status s = RunSampleEpisodes(spec.name, nav.get(), world.get(), episodes, a.first, vo,
                                   link.get(), a.out_dir, hooks, &successes, &ran);
      !s.ok())
    return Fail(spec.name, "episodes", s);
  double deadline = 0.0;
  bool stopped = false;
  if (Status s = link->MeasureWatchdog(&deadline, &stopped); !s.ok())
    return Fail(spec.name, "watchdog check", s);
  std::printf(
      "watchdog check: controller silent -> stop reached the robot %.2f s after the last "
      "target (deadline %.2f s), robot %s\n",
      deadline, lo.streamer.watchdog_s, stopped ? "stopped" : "STILL MOVING");
  if (!stopped) return 3;
  return successes == ran && ran > 0 ? 0 : 2;
}

// Real robot: a slow twist for `duration` s through the MotionStreamer; then the
// controller goes silent and the watchdog must stop the robot; then an explicit stop.
// Ctrl-C stops at once.
int RunBringUp(const UnitreeSampleSpec& spec, const BringUpArgs& a) {
  dds::DomainOptions d;
  d.domain_id = a.domain;
  if (Status s = ResolveNetworkInterface(a.network_interface, &d.network_interface); !s.ok())
    return Fail(spec.name, "--network-interface", s);
  if (a.simulated_peer && d.network_interface == "lo") {
    d = SimDomain(a.domain, spec.name);
  }
  dds::Participant p;
  if (Status s = p.Open(d); !s.ok()) return Fail(spec.name, "DDS participant", s);
  // Dry run of the bring-up without a robot: the simulated peer on its own participant.
  dds::Participant peer_participant;
  dds::SimulatedUnitreeRobot peer;
  if (a.simulated_peer) {
    dds::SimulatedUnitreeRobotOptions ro;
    ro.flavor = spec.flavor;
    ro.service = a.service;
    if (Status s = peer_participant.Open(d); !s.ok()) return Fail(spec.name, "peer", s);
    if (Status s = peer.Open(peer_participant, ro); !s.ok()) return Fail(spec.name, "peer", s);
    if (Status s = peer.Start(); !s.ok()) return Fail(spec.name, "peer", s);
  }
  std::printf("%s bring-up: domain %u on %s, service '%s'; waiting for the robot...\n", spec.name,
              a.domain, d.network_interface.c_str(), a.service.c_str());
  std::fflush(stdout);
  std::unique_ptr<dds::VelocityClient> client;
  if (Status s = OpenVelocityClient(p, spec.flavor, a.service, 5.0, &client); !s.ok())
    return Fail(spec.name, "no robot answers on rt/api/" + a.service + "/request", s);
  dds::MotionStreamerOptions mo;  // bring-up: slow limits regardless of the request
  mo.max_vx = 0.3;
  mo.max_vy = 0.2;
  mo.max_wz = 0.5;
  dds::MotionStreamer streamer;
  if (Status s = streamer.Init(std::move(client), mo); !s.ok())
    return Fail(spec.name, "streamer", s);
  InstallStopHandler();
  const auto t0 = std::chrono::steady_clock::now();
  auto clock = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  double next_print = 0.0;
  int rc = 0;
  while (!g_stop_requested && clock() < a.duration) {
    const double now = clock();
    Status s = streamer.SetTarget(a.vx, a.vy, a.wz, now);
    if (s.ok()) s = streamer.Tick(now);
    if (!s.ok()) {
      std::fprintf(stderr, "%s: send failed: %s\n", spec.name, s.message().c_str());
      rc = 1;
      break;
    }
    if (now >= next_print) {
      next_print += 1.0;
      std::printf("t=%5.1f  target vx %.2f vy %.2f wz %.2f  sent %llu\n", now, streamer.target_vx(),
                  streamer.target_vy(), streamer.target_wz(),
                  static_cast<unsigned long long>(streamer.stats().velocity_sent));
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!g_stop_requested && rc == 0 && streamer.streaming()) {
    // Silent controller: only Tick runs until the watchdog sends its stop.
    const double silent = clock();
    while (streamer.stats().watchdog_stops == 0 && clock() < silent + 2.0 && !g_stop_requested) {
      (void)streamer.Tick(clock());
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const dds::MotionStreamerStats& st = streamer.stats();
    std::printf("watchdog: stop sent %.3f s after the last target (deadline %.2f s)\n",
                st.last_stop_sent_time - st.last_target_time, mo.watchdog_s);
  }
  // Explicit stop in every case (Ctrl-C, error, end of the run).
  const Status s = streamer.Stop(clock());
  std::printf("%s; %llu velocity requests, %llu stops, %llu watchdog stops\n",
              s.ok() ? "stopped" : ("stop FAILED: " + s.message()).c_str(),
              static_cast<unsigned long long>(streamer.stats().velocity_sent),
              static_cast<unsigned long long>(streamer.stats().stops_sent),
              static_cast<unsigned long long>(streamer.stats().watchdog_stops));
  if (a.simulated_peer) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    peer.Stop();
    const dds::SimulatedRobotState r = peer.state();
    std::printf(
        "simulated peer: %llu requests (%llu moves, %llu stops, %llu malformed), twist now "
        "(%.2f, %.2f, %.2f), odometry (%.2f, %.2f, %.2f)\n",
        static_cast<unsigned long long>(r.requests),
        static_cast<unsigned long long>(r.move_requests),
        static_cast<unsigned long long>(r.stop_requests),
        static_cast<unsigned long long>(r.malformed_requests), r.vx, r.vy, r.wz, r.x, r.y, r.yaw);
    if (r.stop_requests == 0 || r.vx != 0.0 || r.vy != 0.0 || r.wz != 0.0) rc = 1;
  }
  return s.ok() ? rc : 1;
}

}  // namespace

int RunUnitreeSample(int argc, char** argv, const UnitreeSampleSpec& spec) {
  CLI::App app{spec.title};
  SimArgs sa;
  sa.config.path = spec.config;
  sa.config.selector = "nearest";
  sa.config.sim_inflation_radius = spec.sim_inflation_radius;
  sa.out_dir = std::string("out/") + spec.name;
  sa.body = spec.body;
  sa.first = spec.default_episode;
  BringUpArgs ba;
  app.add_option("--config", sa.config.path, "navigator configuration (YAML)");
  app.add_option("--house", sa.house, "house seed (simulation)");
  app.add_option("--episode", sa.first, "first episode index in the house");
  app.add_option("--episodes", sa.count, "number of episodes")->check(CLI::PositiveNumber);
  app.add_option("--selector", sa.config.selector, "candidate selector");
  app.add_option("--out", sa.out_dir, "folder for the map pictures");
  app.add_option("--max-seconds", sa.max_seconds, "sim time limit per episode")
      ->check(CLI::PositiveNumber);
  app.add_option("--sim-inflation", sa.config.sim_inflation_radius,
                 "obstacle inflation radius (m) for the synthetic houses; 0 = the config's "
                 "robot_radius");
  app.add_option("--camera-height", sa.camera_height,
                 "sim camera height (m); default: implied by the config");
  app.add_option("--pose", sa.pose, "pose given to the SDK")
      ->check(CLI::IsMember({"slam", "robot-odometry"}));
  app.add_option("--world-radius", sa.body.radius,
                 "sim: the robot's collision disc in the world (m)");
  app.add_option("--world-height", sa.body.height,
                 "sim: the robot's height (m); boxes starting below it block the robot");
  app.add_flag("--trace", sa.trace, "print every frame's navigator output");
  app.add_option("--domain", sa.domain, "DDS domain id (sim: loopback; robot: default 0)")
      ->check(CLI::Range(0u, 232u));
  app.add_option("--service", sa.service, "Unitree motion service name (e.g. sport, loco)");
  app.add_option("--network-interface", ba.network_interface,
                 "real robot: the NIC on the robot's network (e.g. eth0); selects bring-up");
  app.add_option("--duration", ba.duration, "bring-up: seconds to stream the twist")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--simulated-peer", ba.simulated_peer,
               "bring-up dry run: a simulated robot answers in this process (use with "
               "--network-interface lo)");
  app.add_option("--vx", ba.vx, "bring-up: forward speed (m/s, clamped to 0.3)");
  app.add_option("--vy", ba.vy, "bring-up: lateral speed (m/s, clamped to 0.2)");
  app.add_option("--wz", ba.wz, "bring-up: turn rate (rad/s, clamped to 0.5)");
  CLI11_PARSE(app, argc, argv);
  if (!ba.network_interface.empty()) {
    ba.domain = sa.domain;
    ba.service = sa.service;
    return RunBringUp(spec, ba);
  }
  InstallStopHandler();
  return RunSimulation(spec, sa);
}

}  // namespace intentnav::samples
