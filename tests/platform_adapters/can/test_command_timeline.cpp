// The command rate over simulated time: the far side (a base written from the AgileX
// manual) counts the 0x111 frames that arrive, whatever the host loop's tick pattern.
// A fixed timeline gives exactly 50 per second; a send that waits for 20 ms to have
// passed since the previous one gives fewer whenever a tick falls late.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include "intentnav/can/agilex_base_driver.h"
#include "intentnav/can/base_controller.h"
#include "intentnav/can/command_rate_meter.h"
#include "intentnav/can/loopback_transport.h"
#include "manual_agilex_base.h"

namespace intentnav::can {
namespace {

// The host (the SDK's controller and AgileX driver) and the manual base on one bus.
struct Rig {
  Rig() : host(bus.Connect()), robot(bus.Connect()), base(robot.get()), driver(host.get()) {
    EXPECT_TRUE(BaseController::Create(&driver, {}, &ctl).ok());
    EXPECT_TRUE(driver.Enable(now).ok());
  }
  // One host loop iteration `dt` after the previous one, with a fresh command.
  void Tick(double dt) {
    now += dt;
    base.Step(now);
    (void)ctl->SetVelocity({0.2, 0.0, 0.0}, now);
    (void)ctl->Tick(now);
  }
  LoopbackBus bus;
  std::unique_ptr<FrameTransport> host, robot;
  test::ManualAgilexBase base;
  AgilexBaseDriver driver;
  std::unique_ptr<BaseController> ctl;
  double now = 0.0;
};

// Runs `seconds` of commanded motion with ticks spaced by tick(i) and returns the frames
// per second the base received after the first second.
double MeasuredRate(const std::function<double(int)>& tick, double seconds) {
  Rig rig;
  for (int i = 0; rig.now < seconds + 1.0; ++i) rig.Tick(tick(i));
  int counted = 0;
  for (const auto& c : rig.base.commands) counted += c.t > 1.0 ? 1 : 0;
  return counted / (rig.now - 1.0);
}

TEST(CommandTimeline, FiftyHertzOnAverageWhateverTheTickPattern) {
  struct Case {
    const char* name;
    std::function<double(int)> tick;
  } cases[] = {
      {"10 ms", [](int) { return 0.010; }},
      {"10.3 ms (a 10 ms sleep plus loop work)", [](int) { return 0.0103; }},
      {"7 ms", [](int) { return 0.007; }},
      {"13 ms", [](int) { return 0.013; }},
      {"9-12 ms jitter", [](int i) { return 0.009 + 0.001 * ((i * 7919) % 4); }},
  };
  for (const Case& c : cases) {
    const double rate = MeasuredRate(c.tick, 20.0);
    std::printf("ticks every %s: %.3f commands/s\n", c.name, rate);
    // Over 20 s a frame more or less is the edge of the window: 0.05 Hz.
    EXPECT_NEAR(rate, 50.0, 0.06) << c.name;
  }
}

TEST(CommandTimeline, AStalledLoopSkipsSlotsInsteadOfBursting) {
  Rig rig;
  while (rig.now < 1.0 - 1e-9) rig.Tick(0.005);
  const std::size_t before = rig.base.commands.size();
  rig.Tick(0.1);  // the host loop stalls for 100 ms (well inside the 300 ms watchdogs)
  rig.base.Step(rig.now + 0.001);
  // One command at the end of the stall, not the five slots it missed.
  EXPECT_EQ(rig.base.commands.size() - before, 1u);
  const std::size_t after_stall = rig.base.commands.size();
  const double until = rig.now + 1.0;
  while (rig.now < until - 1e-9) rig.Tick(0.005);
  EXPECT_NEAR(static_cast<double>(rig.base.commands.size() - after_stall), 50.0, 1.0);
}

TEST(CommandTimeline, RateMeterReadsTheAchievedRate) {
  Rig rig;
  CommandRateMeter meter;
  EXPECT_EQ(meter.rate(), 0.0);
  for (int i = 0; rig.now < 5.0; ++i) {
    rig.Tick(0.007);
    meter.Observe(rig.ctl->status(), rig.now);
  }
  // 7 ms ticks land each send up to 7 ms late, never drifting: 50 Hz within that jitter.
  EXPECT_NEAR(meter.rate(), 50.0, 50.0 * 0.007 / meter.seconds() + 1e-9);
  EXPECT_GT(meter.commands(), 240u);
}

}  // namespace
}  // namespace intentnav::can
