// wheeled_can: ObjectNav on a CAN-bus wheeled base. In simulation (the default) it runs the
// whole loop offline: synthetic RGB-D -> SDK Navigator -> BaseController (SDK planner and
// path follower, limits, watchdog) -> AgileX UGV v2 frames over an in-process loopback bus
// or slcan on a pseudo-terminal pair -> simulated base -> wheel-odometry pose back into the
// SDK. With --can-interface (SocketCAN) or --slcan-device it talks to a real base instead
// and runs the bring-up check: enable, optional slow test motion, status once a second.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "can_base_link.h"
#include "intentnav/can/base_config.h"
#include "intentnav/can/command_rate_meter.h"
#include "intentnav/config/yaml_config.h"
#include "intentnav/sim/benchmark/episode_media.h"
#include "intentnav/sim/closed_loop/velocity_loop.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/world/house.h"
#include "sample_support.h"

namespace {

using namespace intentnav;

int Fail(const std::string& what, const Status& s) { return samples::Fail("wheeled_can", what, s); }

int RunSimulation(const std::string& config, const samples::CanBaseLinkOptions& link_options,
                  uint32_t house, int first, int count, const std::string& selector,
                  double max_seconds, const std::string& out_dir) {
  runtime::NavigatorOptions no;
  if (Status s = config::LoadNavigatorOptionsFile(config, &no); !s.ok())
    return Fail("config " + config, s);
  if (!selector.empty()) no.selection.selector = selector;
  std::unique_ptr<runtime::Navigator> nav;
  if (Status s = runtime::Navigator::Create(no, &nav); !s.ok()) return Fail("navigator", s);
  std::unique_ptr<sim::HouseWorld> world;
  if (Status s = sim::HouseWorld::Create(house, sim::AgentBody{}, &world); !s.ok())
    return Fail("house", s);
  std::vector<sim::Episode> episodes;
  if (Status s = sim::GenerateEpisodes(world->house(), first + count, 0, {}, &episodes); !s.ok())
    return Fail("episodes", s);
  std::unique_ptr<samples::CanBaseLink> link;
  if (Status s = samples::CanBaseLink::Create(nav.get(), link_options, &link); !s.ok())
    return Fail("CAN link", s);

  sim::VelocityLoopOptions vo;
  vo.profile = sim::WheeledMecanumProfile();
  if (link_options.base.protocol == "agilex") vo.profile.max_vy = 0.0;  // skid-steer Scout
  vo.max_seconds = max_seconds;
  samples::SampleEpisodeHooks hooks;
  hooks.progress = [&](const runtime::UpdateResult&) {
    const can::BaseControllerStatus cs = link->controller_status();
    char text[128];
    std::snprintf(text, sizeof text, "base %s  stop %s  cmd vx %.2f wz %.2f",
                  can::DriverStateName(cs.driver.state), can::SafetyStopName(cs.stop),
                  cs.commanded.vx, cs.commanded.wz);
    return std::string(text);
  };
  hooks.report = [&](const sim::Episode&, const sim::VelocityLoopResult& r) {
    const can::BaseControllerStatus cs = link->controller_status();
    const can::BusHealth bus = link->host_bus();
    std::printf(
        "     base %s over %s: %llu commands, %llu feedback frames, %llu rejected; bus tx %llu "
        "rx %llu; watchdog trips %llu; odometry drift max %.3f m; blocked ticks %d\n",
        link_options.base.protocol.c_str(), link_options.transport.c_str(),
        static_cast<unsigned long long>(cs.commands_sent),
        static_cast<unsigned long long>(cs.driver.feedback.frames),
        static_cast<unsigned long long>(cs.driver.feedback.rejected),
        static_cast<unsigned long long>(bus.tx_frames),
        static_cast<unsigned long long>(bus.rx_frames),
        static_cast<unsigned long long>(cs.watchdog_trips),
        std::max(r.max_pose_error, link->odometry_drift()), r.blocked_ticks);
  };
  int successes = 0, ran = 0;
  if (Status s = samples::RunSampleEpisodes("wheeled_can", nav.get(), world.get(), episodes, first,
                                            vo, link.get(), out_dir, hooks, &successes, &ran);
      !s.ok())
    return Fail("episodes", s);
  return successes == ran && ran > 0 ? 0 : 2;
}

// Bring-up on a real base: enable, hold zero (or a slow test twist), print status at 1 Hz.
int RunRobot(const can::BaseConfig& config, double duration, double vx, double wz) {
  std::unique_ptr<can::FrameTransport> transport;
  if (Status s = can::OpenCanTransport(config.transport, config.slcan_bitrate, &transport); !s.ok())
    return Fail(config.transport, s);
  std::unique_ptr<can::BaseDriver> driver_ptr;
  if (Status s = can::CreateBaseDriver(config, transport.get(), &driver_ptr); !s.ok())
    return Fail("driver", s);
  can::BaseDriver& driver = *driver_ptr;
  std::unique_ptr<can::BaseController> ctl;
  if (Status s = can::BaseController::Create(&driver, config.controller, &ctl); !s.ok())
    return Fail("controller", s);
  std::printf("%s base on %s: enabling; Ctrl-C stops and disables it\n", driver.name(),
              config.transport.c_str());
  samples::InstallStopHandler();
  const auto t0 = std::chrono::steady_clock::now();
  auto clock = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  if (Status s = driver.Enable(clock()); !s.ok()) return Fail("enable", s);
  double next_print = 0.0;
  can::CommandRateMeter rate;
  while (!samples::g_stop_requested && clock() < duration) {
    const double now = clock();
    (void)ctl->SetVelocity({vx, 0.0, wz}, now);
    (void)ctl->Tick(now);
    rate.Observe(ctl->status(), now);
    if (now >= next_print) {
      next_print += 1.0;
      const can::BaseControllerStatus st = ctl->status();
      std::printf(
          "t=%5.1f  base %-12s stop %-16s measured vx %.2f wz %.2f  odom (%.2f, %.2f)  %s\n", now,
          can::DriverStateName(st.driver.state), can::SafetyStopName(st.stop),
          st.driver.feedback.measured.vx, st.driver.feedback.measured.wz,
          st.driver.feedback.odometry.x, st.driver.feedback.odometry.y, st.driver.fault.c_str());
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (rate.seconds() > 0.0) {
    std::printf(
        "achieved command rate %.2f Hz (%llu command periods in %.2f s; configured %.0f "
        "Hz)\n",
        rate.rate(), static_cast<unsigned long long>(rate.commands()), rate.seconds(),
        config.controller.command_rate);
  }
  (void)ctl->Estop(true, clock());
  (void)driver.Disable(clock());
  std::printf("stopped and disabled\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wheeled_can: ObjectNav on a CAN-bus wheeled base (simulated by default)"};
  std::string config = std::string(INTENTNAV_CONFIG_DIR) + "/habitat_sim.yaml";
  samples::CanBaseLinkOptions link;
  uint32_t house = 100003;
  int first = 1, count = 1;
  std::string selector = "nearest", out_dir = "out/wheeled_can", can_if, slcan_dev;
  double max_seconds = 240.0, duration = 10.0, vx = 0.0, wz = 0.0;
  uint32_t bitrate = 500000;
  app.add_option("--config", config, "navigator configuration (YAML)");
  std::string base_config, protocol;
  app.add_option("--base-config", base_config,
                 "base configuration (YAML; default configs/platform/agilex_scout.yaml, or "
                 "cia402_mecanum.yaml with --protocol cia402)");
  app.add_option("--protocol", protocol, "base protocol (overrides the base configuration)")
      ->check(CLI::IsMember({"agilex", "cia402"}));
  app.add_option("--transport", link.transport, "simulated CAN link")
      ->check(CLI::IsMember({"loopback", "slcan-pty"}));
  app.add_option("--house", house, "house seed (simulation)");
  app.add_option("--episode", first, "first episode index in the house");
  app.add_option("--episodes", count, "number of episodes")->check(CLI::PositiveNumber);
  app.add_option("--selector", selector, "candidate selector");
  app.add_option("--max-seconds", max_seconds, "sim time limit per episode")
      ->check(CLI::PositiveNumber);
  app.add_option("--out", out_dir, "folder for the map pictures");
  app.add_option("--can-interface", can_if, "real robot: SocketCAN interface, e.g. can0");
  app.add_option("--slcan-device", slcan_dev, "real robot: slcan adapter, e.g. /dev/ttyACM0");
  app.add_option("--bitrate", bitrate, "real robot: slcan bitrate");
  app.add_option("--duration", duration, "real robot: seconds to run the bring-up");
  app.add_option("--test-vx", vx, "real robot: forward test speed (m/s), default 0");
  app.add_option("--test-wz", wz, "real robot: turn test rate (rad/s), default 0");
  CLI11_PARSE(app, argc, argv);

  if (base_config.empty()) {
    base_config = std::string(INTENTNAV_CONFIG_DIR) + "/platform/" +
                  (protocol == "cia402" ? "cia402_mecanum.yaml" : "agilex_scout.yaml");
  }
  if (Status s = can::LoadBaseConfigFile(base_config, &link.base); !s.ok())
    return Fail("base config " + base_config, s);
  if (!protocol.empty()) link.base.protocol = protocol;
  if (!can_if.empty() || !slcan_dev.empty()) {
    can::BaseConfig real = link.base;
    real.transport = !can_if.empty() ? "socketcan:" + can_if : "slcan:" + slcan_dev;
    real.slcan_bitrate = bitrate;
    return RunRobot(real, duration, vx, wz);
  }
  return RunSimulation(config, link, house, first, count, selector, max_seconds, out_dir);
}
