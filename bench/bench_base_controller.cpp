// Cost of one 50 Hz control tick of the CAN base controller, host side only: driver Poll
// (decode the feedback frames of one period), watchdog, limits and the command frame(s) on
// the in-process bus. The simulated base runs outside the timed region, so the figure is
// what the SDK adds to a robot's control loop.
// Run: taskset -c 1 build/bench/intentnav_bench_base_controller --benchmark_repetitions=9
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>

#include "intentnav/can/base_config.h"
#include "intentnav/can/base_controller.h"
#include "intentnav/can/loopback_transport.h"
#include "intentnav/sim/can/simulated_can_base.h"

namespace {

using namespace intentnav;

void BM_ControllerTick(benchmark::State& state) {
  can::BaseConfig config;
  config.protocol = state.range(0) == 0 ? "agilex" : "cia402";
  if (config.protocol == "cia402") config.cia402.kinematics.signs = {1, -1, 1, -1};
  can::LoopbackBus bus;
  auto host = bus.Connect();
  auto robot = bus.Connect();
  std::unique_ptr<can::BaseDriver> driver;
  std::unique_ptr<can::SimulatedCanBase> sim;
  std::unique_ptr<can::BaseController> ctl;
  if (!can::CreateBaseDriver(config, host.get(), &driver).ok() ||
      !can::SimulatedCanBase::Create(config, robot.get(), &sim).ok() ||
      !can::BaseController::Create(driver.get(), config.controller, &ctl).ok()) {
    state.SkipWithError("setup failed");
    return;
  }
  double now = 0.0;
  (void)driver->Enable(now);
  for (int i = 0; i < 100; ++i) {
    now += 0.02;
    (void)sim->Step(now, 0.02);
    (void)ctl->Tick(now);
  }
  if (driver->status().state != can::DriverState::kReady) {
    state.SkipWithError("base did not become ready");
    return;
  }
  for (auto _ : state) {
    state.PauseTiming();
    now += 0.02;
    (void)sim->Step(now, 0.02);
    (void)ctl->SetVelocity({0.3, 0.0, 0.2}, now);
    state.ResumeTiming();
    benchmark::DoNotOptimize(ctl->Tick(now));
  }
  state.SetLabel(config.protocol);
}
BENCHMARK(BM_ControllerTick)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
