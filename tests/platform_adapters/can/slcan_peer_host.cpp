// The host side of the independent-peer tests: the SDK's BaseController over a protocol
// driver on an slcan device, on the wall clock, ticking every 10 ms as an integrator's loop
// would (samples/wheeled_can's bring-up loop). It commands a constant twist, calls
// ClearFault() at the given times, and prints one JSON object per 50 ms and a summary, for
// tests/platform_adapters/can/peers/*.py (the peer on the far side of the link) to check.
//
//   intentnav_slcan_peer_host CONFIG DEVICE BITRATE DURATION VX WZ [CLEAR_FAULT_AT...]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "intentnav/can/base_config.h"
#include "intentnav/can/base_controller.h"
#include "intentnav/can/command_rate_meter.h"

namespace {

using namespace intentnav;

int Fail(const char* what, const Status& s) {
  std::printf("{\"error\": \"%s: %s\"}\n", what, s.message().c_str());
  return 1;
}

void PrintState(double now, const can::BaseControllerStatus& st) {
  const can::DriverFeedback& fb = st.driver.feedback;
  std::printf(
      "{\"t\": %.4f, \"state\": \"%s\", \"stop\": \"%s\", \"sent\": %llu, \"odom\": [%.4f, %.4f, "
      "%.4f], \"measured\": [%.4f, %.4f, %.4f], \"commanded\": [%.4f, %.4f, %.4f], "
      "\"rereferences\": %llu}\n",
      now, can::DriverStateName(st.driver.state), can::SafetyStopName(st.stop),
      static_cast<unsigned long long>(st.commands_sent), fb.odometry.x, fb.odometry.y,
      fb.odometry.yaw, fb.measured.vx, fb.measured.vy, fb.measured.wz, st.commanded.vx,
      st.commanded.vy, st.commanded.wz, static_cast<unsigned long long>(fb.odometry_rereferences));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 7) {
    std::fprintf(stderr, "usage: %s CONFIG DEVICE BITRATE DURATION VX WZ [CLEAR_FAULT_AT...]\n",
                 argv[0]);
    return 2;
  }
  // Line-buffered: the peer reads every line even if this process dies (a sanitizer abort).
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  can::BaseConfig config;
  if (Status s = can::LoadBaseConfigFile(argv[1], &config); !s.ok()) return Fail("config", s);
  const uint32_t bitrate = static_cast<uint32_t>(std::strtoul(argv[3], nullptr, 10));
  const double duration = std::atof(argv[4]);
  const can::BodyTwist twist{std::atof(argv[5]), 0.0, std::atof(argv[6])};
  std::vector<double> clear_at;
  for (int i = 7; i < argc; ++i) clear_at.push_back(std::atof(argv[i]));

  std::unique_ptr<can::FrameTransport> transport;
  if (Status s = can::OpenCanTransport(std::string("slcan:") + argv[2], bitrate, &transport);
      !s.ok())
    return Fail("slcan", s);
  std::unique_ptr<can::BaseDriver> driver;
  if (Status s = can::CreateBaseDriver(config, transport.get(), &driver); !s.ok())
    return Fail("driver", s);
  std::unique_ptr<can::BaseController> ctl;
  if (Status s = can::BaseController::Create(driver.get(), config.controller, &ctl); !s.ok())
    return Fail("controller", s);

  const auto t0 = std::chrono::steady_clock::now();
  auto clock = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  if (Status s = driver->Enable(clock()); !s.ok()) return Fail("enable", s);
  double next_print = 0.0;
  can::CommandRateMeter rate;
  std::size_t next_clear = 0;
  while (clock() < duration) {
    const double now = clock();
    (void)ctl->SetVelocity(twist, now);
    (void)ctl->Tick(now);
    const can::BaseControllerStatus st = ctl->status();
    rate.Observe(st, now);
    if (next_clear < clear_at.size() && now >= clear_at[next_clear]) {
      ++next_clear;
      const Status s = driver->ClearFault(now);
      std::printf("{\"t\": %.4f, \"clear_fault\": %s}\n", now, s.ok() ? "true" : "false");
    }
    if (now >= next_print) {
      next_print += 0.05;
      PrintState(now, st);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const double end = clock();
  const can::BaseControllerStatus st = ctl->status();
  PrintState(end, st);
  std::printf("{\"summary\": true, \"commands_sent\": %llu, \"rate_hz\": %.3f}\n",
              static_cast<unsigned long long>(st.commands_sent), rate.rate());
  (void)ctl->Estop(true, end);
  (void)driver->Disable(end);
  return 0;
}
