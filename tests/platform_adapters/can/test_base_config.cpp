// The base configuration files and their loader (strict keys, ranges named), the transport
// and driver factories, and the simulated base of each protocol driven by its real driver.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "intentnav/can/base_config.h"
#include "intentnav/can/loopback_transport.h"
#include "intentnav/sim/can/simulated_can_base.h"

namespace intentnav::can {
namespace {

const std::string kDir = std::string(INTENTNAV_CONFIG_DIR) + "/platform/";

TEST(BaseConfig, ShippedConfigsLoad) {
  BaseConfig a;
  ASSERT_TRUE(LoadBaseConfigFile(kDir + "agilex_scout.yaml", &a).ok());
  EXPECT_EQ(a.protocol, "agilex");
  EXPECT_EQ(a.transport, "socketcan:can0");
  EXPECT_DOUBLE_EQ(a.controller.limits.max_vx, 0.5);
  EXPECT_DOUBLE_EQ(a.controller.command_timeout, 0.3);
  EXPECT_DOUBLE_EQ(a.agilex.odometry_track_width, 0.5);
  EXPECT_FALSE(a.agilex.omni);
  BaseConfig c;
  ASSERT_TRUE(LoadBaseConfigFile(kDir + "cia402_mecanum.yaml", &c).ok());
  EXPECT_EQ(c.protocol, "cia402");
  EXPECT_EQ(c.cia402.front_node, 1);
  EXPECT_EQ(c.cia402.rear_node, 2);
  EXPECT_EQ(c.cia402.kinematics.signs, (std::array<int, 4>{1, -1, 1, -1}));
  EXPECT_DOUBLE_EQ(c.cia402.kinematics.wheel_radius, 0.05);
  EXPECT_EQ(c.cia402.velocity_path, Cia402VelocityPath::kRpdo);
  EXPECT_EQ(c.cia402.ramp_subindices, (std::vector<uint8_t>{1, 2}));
  BaseConfig single;
  ASSERT_TRUE(ParseBaseConfig("base: {cia402: {ramp_subindices: [0]}}", &single).ok());
  EXPECT_EQ(single.cia402.ramp_subindices, (std::vector<uint8_t>{0}));
  EXPECT_DOUBLE_EQ(c.controller.limits.max_vy, 0.3);
}

TEST(BaseConfig, BadConfigsNameTheKeyAndChangeNothing) {
  const struct {
    const char* yaml;
    StatusCode code;
    const char* key;
  } cases[] = {
      {"base: {limits: {max_speed: 1}}", StatusCode::kConfigUnknownKey, "base.limits.max_speed"},
      {"base: {protocol: canopen}", StatusCode::kConfigInvalidValue, "base.protocol"},
      {"base: {limits: {max_vx: -1}}", StatusCode::kConfigInvalidValue, "limits.max_vx"},
      {"base: {watchdog: {command_timeout: 0}}", StatusCode::kConfigInvalidValue,
       "command_timeout"},
      {"base: {cia402: {wheel_signs: [1, 2, 1, 1]}}", StatusCode::kConfigInvalidValue,
       "wheel_signs"},
      {"base: {cia402: {front_node: 200}}", StatusCode::kConfigInvalidValue, "node"},
      {"base: {cia402: {velocity_path: sync}}", StatusCode::kConfigInvalidValue, "velocity_path"},
      {"base: {agilex: {lateral_sign: 3}}", StatusCode::kConfigInvalidValue, "lateral_sign"},
      {"base: {cia402: {ramp_subindices: [1, x]}}", StatusCode::kConfigInvalidValue,
       "ramp_subindices"},
      {"base: {command_rate: fast}", StatusCode::kConfigInvalidValue, "base.command_rate"},
      {"base: [1, 2", StatusCode::kConfigParse, "YAML"},
      {"wheels: 4", StatusCode::kConfigUnknownKey, "wheels"},
      // A second document would be ignored silently otherwise.
      {"base: {protocol: agilex}\n---\nbase: {protocol: cia402}\n", StatusCode::kConfigParse,
       "2 or more documents"},
      // yaml-cpp 0.7's LoadAll loops forever on a lone ',' (found by fuzz_capi_config).
      {",", StatusCode::kConfigParse, "2 or more documents"},
  };
  for (const auto& c : cases) {
    BaseConfig cfg;
    cfg.transport = "untouched";
    const Status s = ParseBaseConfig(c.yaml, &cfg);
    EXPECT_EQ(s.code(), c.code) << c.yaml << ": " << s.message();
    EXPECT_NE(s.message().find(c.key), std::string::npos) << c.yaml << ": " << s.message();
    EXPECT_EQ(cfg.transport, "untouched") << c.yaml;
  }
  BaseConfig cfg;
  EXPECT_EQ(LoadBaseConfigFile("/nonexistent/base.yaml", &cfg).code(), StatusCode::kIo);
  // Not a regular file: refused before anything is read (a FIFO or /dev/zero would block or
  // fill memory).
  EXPECT_EQ(LoadBaseConfigFile("/dev/zero", &cfg).code(), StatusCode::kConfigFileRejected);
  EXPECT_EQ(LoadBaseConfigFile("/tmp", &cfg).code(), StatusCode::kConfigFileRejected);
  EXPECT_EQ(ParseBaseConfig("", nullptr).code(), StatusCode::kNullArgument);
}

TEST(BaseConfig, TransportAndDriverFactories) {
  std::unique_ptr<FrameTransport> t;
  Status s = OpenCanTransport("carrier-pigeon", 500000, &t);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("socketcan:<interface>"), std::string::npos);
  // Here (no CAN in the kernel) or on a machine without that interface: an error, no abort.
  EXPECT_FALSE(OpenCanTransport("socketcan:intentnav-none0", 500000, &t).ok());
  EXPECT_FALSE(OpenCanTransport("slcan:/nonexistent/ttyACM9", 500000, &t).ok());

  LoopbackBus bus;
  auto end = bus.Connect();
  BaseConfig c;
  std::unique_ptr<BaseDriver> d;
  ASSERT_TRUE(CreateBaseDriver(c, end.get(), &d).ok());
  EXPECT_STREQ(d->name(), "agilex_v2");
  c.protocol = "cia402";
  ASSERT_TRUE(CreateBaseDriver(c, end.get(), &d).ok());
  EXPECT_STRNE(d->name(), "agilex_v2");
  c.protocol = "tank";
  EXPECT_EQ(CreateBaseDriver(c, end.get(), &d).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(CreateBaseDriver(c, nullptr, &d).code(), StatusCode::kNullArgument);
}

// Each protocol's real driver against its simulated base on one link: enable, then the
// commanded twist is what the simulated wheels drive.
TEST(BaseConfig, SimulatedBasesFollowTheirDrivers) {
  for (const char* file : {"agilex_scout.yaml", "cia402_mecanum.yaml"}) {
    BaseConfig c;
    ASSERT_TRUE(LoadBaseConfigFile(kDir + file, &c).ok());
    LoopbackBus bus;
    auto host = bus.Connect();
    auto robot = bus.Connect();
    std::unique_ptr<BaseDriver> driver;
    std::unique_ptr<SimulatedCanBase> sim;
    ASSERT_TRUE(CreateBaseDriver(c, host.get(), &driver).ok());
    ASSERT_TRUE(SimulatedCanBase::Create(c, robot.get(), &sim).ok());
    double now = 0.0;
    ASSERT_TRUE(driver->Enable(now).ok());
    for (int i = 0; i < 100 && driver->status().state != DriverState::kReady; ++i) {
      now += 0.01;
      ASSERT_TRUE(sim->Step(now, 0.01).ok());
      (void)driver->Poll(now);
    }
    ASSERT_EQ(driver->status().state, DriverState::kReady) << file;
    const BodyTwist cmd{0.3, 0.0, 0.4};
    for (int i = 0; i < 200; ++i) {
      now += 0.01;
      ASSERT_TRUE(driver->SendVelocity(cmd, now).ok());
      ASSERT_TRUE(sim->Step(now, 0.01).ok());
      (void)driver->Poll(now);
    }
    EXPECT_NEAR(sim->velocity().vx, 0.3, 0.01) << file;
    EXPECT_NEAR(sim->velocity().vy, 0.0, 0.01) << file;
    EXPECT_NEAR(sim->velocity().wz, 0.4, 0.02) << file;
    EXPECT_NEAR(driver->status().feedback.measured.vx, 0.3, 0.01) << file;
    const Status rc = sim->Set(SimCondition::kRcOverride, true);
    EXPECT_EQ(rc.ok(), c.protocol == "agilex") << file;
  }
}

}  // namespace
}  // namespace intentnav::can
