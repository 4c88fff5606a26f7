#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "intentnav/can/agilex_protocol.h"

namespace intentnav::can::agilex {
namespace {

CanFrame Frame(uint32_t id, std::initializer_list<uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.dlc = static_cast<uint8_t>(bytes.size());
  std::size_t i = 0;
  for (uint8_t b : bytes) f.data[i++] = b;
  return f;
}

TEST(AgilexProtocol, EncodeMotionIsBigEndianWithProtocolUnits) {
  CanFrame f;
  ASSERT_TRUE(EncodeMotion(0.5, -0.3, 0.258, 0.1, &f).ok());
  EXPECT_EQ(f.id, 0x111u);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_FALSE(f.extended);
  // 500 mm/s = 0x01F4; -300 mrad/s = 0xFED4; 258 mm/s = 0x0102; 100 mrad = 0x0064.
  const std::array<uint8_t, 8> expected{0x01, 0xF4, 0xFE, 0xD4, 0x01, 0x02, 0x00, 0x64};
  EXPECT_EQ(f.data, expected);
  MotionState m;
  ASSERT_TRUE(DecodeMotionCommand(f, &m).ok());
  EXPECT_DOUBLE_EQ(m.linear, 0.5);
  EXPECT_DOUBLE_EQ(m.angular, -0.3);
  EXPECT_DOUBLE_EQ(m.lateral, 0.258);
  EXPECT_DOUBLE_EQ(m.steering, 0.1);
}

TEST(AgilexProtocol, EncodeMotionSaturatesAndRejectsNaN) {
  CanFrame f;
  ASSERT_TRUE(EncodeMotion(100.0, -100.0, 0.0, 0.0, &f).ok());
  MotionState m;
  ASSERT_TRUE(DecodeMotionCommand(f, &m).ok());
  EXPECT_DOUBLE_EQ(m.linear, 32.767);
  EXPECT_DOUBLE_EQ(m.angular, -32.768);

  CanFrame untouched = Frame(0x123, {1, 2, 3});
  Status s = EncodeMotion(std::nan(""), 0.0, 0.0, 0.0, &untouched);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("linear"), std::string::npos);
  EXPECT_EQ(untouched.id, 0x123u);
  EXPECT_EQ(EncodeMotion(0.0, std::numeric_limits<double>::infinity(), 0.0, 0.0, &f).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeMotion(0.0, 0.0, 0.0, 0.0, nullptr).code(), StatusCode::kNullArgument);
}

TEST(AgilexProtocol, SimpleCommands) {
  EXPECT_EQ(EncodeControlMode(true), Frame(0x421, {0x01}));
  EXPECT_EQ(EncodeControlMode(false), Frame(0x421, {0x00}));
  EXPECT_EQ(EncodeBrake(true), Frame(0x131, {0x01}));
  EXPECT_EQ(EncodeBrake(false), Frame(0x131, {0x00}));
  EXPECT_EQ(EncodeFaultClear().id, 0x441u);
  bool can_mode = false;
  ASSERT_TRUE(DecodeControlMode(EncodeControlMode(true), &can_mode).ok());
  EXPECT_TRUE(can_mode);
  EXPECT_EQ(DecodeControlMode(Frame(0x421, {0x07}), &can_mode).code(),
            StatusCode::kInvalidArgument);
}

TEST(AgilexProtocol, DecodeSystemStatus) {
  // e-stop, RC mode, 26.4 V (264 = 0x0108), battery warning + high-level comm, counter 0x2A.
  const CanFrame f = Frame(0x211, {0x01, 0x03, 0x01, 0x08, 0x02, 0x02, 0x00, 0x2A});
  SystemStatus s;
  ASSERT_TRUE(DecodeSystemStatus(f, &s).ok());
  EXPECT_EQ(s.vehicle_state, VehicleState::kEstop);
  EXPECT_EQ(s.control_mode, ControlMode::kRc);
  EXPECT_NEAR(s.battery_voltage, 26.4, 1e-12);
  EXPECT_EQ(s.error_bits, kErrBatteryWarning | kErrHighLevelComm);
  EXPECT_EQ(s.counter, 0x2A);
  EXPECT_TRUE(RcOverride(s));
  EXPECT_EQ(EncodeSystemStatus(s), f);  // round trip
  const auto names = ErrorBitNames(s.error_bits);
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[0], "battery_warning");
  EXPECT_EQ(names[1], "high_level_comm");
  EXPECT_EQ(ErrorBitNames(0x0400 | kErrMotor3Comm),
            (std::vector<std::string>{"motor3_comm", "unknown_0x0400"}));
  EXPECT_STREQ(ControlModeName(s.control_mode), "rc");
  EXPECT_STREQ(VehicleStateName(s.vehicle_state), "estop");

  s.control_mode = ControlMode::kCan;
  EXPECT_FALSE(RcOverride(s));
  EXPECT_EQ(DecodeSystemStatus(Frame(0x211, {3, 0, 0, 0, 0, 0, 0, 0}), &s).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeSystemStatus(Frame(0x211, {0, 9, 0, 0, 0, 0, 0, 0}), &s).code(),
            StatusCode::kInvalidArgument);
}

TEST(AgilexProtocol, DecodeOdometryAndActuator) {
  // left = -1500 mm (0xFFFFFA24), right = 70000 mm (0x00011170).
  Odometry o;
  ASSERT_TRUE(
      DecodeOdometry(Frame(0x311, {0xFF, 0xFF, 0xFA, 0x24, 0x00, 0x01, 0x11, 0x70}), &o).ok());
  EXPECT_DOUBLE_EQ(o.left, -1.5);
  EXPECT_DOUBLE_EQ(o.right, 70.0);
  EXPECT_EQ(EncodeOdometry(o), Frame(0x311, {0xFF, 0xFF, 0xFA, 0x24, 0x00, 0x01, 0x11, 0x70}));

  // motor 3: -1200 rpm (0xFB50), 12.5 A (125 = 0x007D), pulses 0x01020304.
  ActuatorHighSpeed a;
  const CanFrame af = Frame(0x253, {0xFB, 0x50, 0x00, 0x7D, 0x01, 0x02, 0x03, 0x04});
  ASSERT_TRUE(DecodeActuatorHighSpeed(af, &a).ok());
  EXPECT_EQ(a.motor, 3);
  EXPECT_EQ(a.rpm, -1200);
  EXPECT_DOUBLE_EQ(a.current, 12.5);
  EXPECT_EQ(a.pulses, 0x01020304);
  CanFrame back;
  ASSERT_TRUE(EncodeActuatorHighSpeed(a, &back).ok());
  EXPECT_EQ(back, af);
  a.motor = 9;
  EXPECT_EQ(EncodeActuatorHighSpeed(a, &back).code(), StatusCode::kInvalidArgument);
}

TEST(AgilexProtocol, WrongIdOrDlcIsAClearError) {
  MotionState m;
  Status s = DecodeMotionState(Frame(0x211, {0, 0, 0, 0, 0, 0, 0, 0}), &m);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("0x221"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("0x211"), std::string::npos) << s.message();

  s = DecodeMotionState(Frame(0x221, {0, 0, 0, 0}), &m);
  EXPECT_EQ(s.code(), StatusCode::kSizeMismatch);
  EXPECT_NE(s.message().find("DLC 8"), std::string::npos) << s.message();

  Odometry o;
  EXPECT_EQ(DecodeOdometry(Frame(0x311, {0, 0, 0, 0, 0, 0, 0}), &o).code(),
            StatusCode::kSizeMismatch);
  ActuatorHighSpeed a;
  EXPECT_EQ(DecodeActuatorHighSpeed(Frame(0x259, {0, 0, 0, 0, 0, 0, 0, 0}), &a).code(),
            StatusCode::kInvalidArgument);
  CanFrame ext = Frame(0x221, {0, 0, 0, 0, 0, 0, 0, 0});
  ext.extended = true;
  EXPECT_EQ(DecodeMotionState(ext, &m).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeMotionState(Frame(0x221, {0, 0, 0, 0, 0, 0, 0, 0}), nullptr).code(),
            StatusCode::kNullArgument);
}

TEST(AgilexProtocol, DispatcherUpdatesFeedbackAndIgnoresUnknownIds) {
  Feedback fb;
  DecodeResult r = DecodeResult::kApplied;
  ASSERT_TRUE(Decode(Frame(0x700, {0x05}), &fb, &r).ok());
  EXPECT_EQ(r, DecodeResult::kIgnored);
  EXPECT_FALSE(fb.has_status || fb.has_motion || fb.has_odometry);

  CanFrame motion;
  ASSERT_TRUE(EncodeMotionState({0.2, 0.1, 0.0, 0.0}, &motion).ok());
  ASSERT_TRUE(Decode(motion, &fb, &r).ok());
  EXPECT_EQ(r, DecodeResult::kApplied);
  EXPECT_TRUE(fb.has_motion);
  EXPECT_DOUBLE_EQ(fb.motion.linear, 0.2);

  ASSERT_TRUE(Decode(Frame(0x211, {0, 1, 0, 250, 0, 0, 0, 7}), &fb, &r).ok());
  EXPECT_TRUE(fb.has_status);
  EXPECT_EQ(fb.status.control_mode, ControlMode::kCan);
  EXPECT_DOUBLE_EQ(fb.status.battery_voltage, 25.0);
  EXPECT_EQ(fb.status.counter, 7);

  ASSERT_TRUE(Decode(EncodeOdometry({1.0, 2.0}), &fb, &r).ok());
  EXPECT_TRUE(fb.has_odometry);
  EXPECT_DOUBLE_EQ(fb.odometry.right, 2.0);

  ASSERT_TRUE(Decode(Frame(0x258, {0, 10, 0, 0, 0, 0, 0, 1}), &fb, &r).ok());
  EXPECT_TRUE(fb.has_actuator[7]);
  EXPECT_EQ(fb.actuators[7].rpm, 10);

  // A malformed known frame is an error and leaves the earlier value in place.
  Status s = Decode(Frame(0x221, {0xFF}), &fb, &r);
  EXPECT_EQ(s.code(), StatusCode::kSizeMismatch);
  EXPECT_DOUBLE_EQ(fb.motion.linear, 0.2);
}

TEST(AgilexProtocol, DetectsProtocolVersion) {
  ProtocolDetector d;
  EXPECT_EQ(d.Check().code(), StatusCode::kNotReady);
  d.Observe(Frame(0x311, {}));
  EXPECT_EQ(d.version(), ProtocolVersion::kUnknown);
  d.Observe(Frame(0x151, {}));
  EXPECT_EQ(d.version(), ProtocolVersion::kV1);
  EXPECT_EQ(d.Check().code(), StatusCode::kUnsupportedEncoding);

  ProtocolDetector d2;
  d2.Observe(Frame(0x241, {}));
  EXPECT_EQ(d2.version(), ProtocolVersion::kV2);
  EXPECT_TRUE(d2.Check().ok());
  ProtocolDetector d3;
  d3.Observe(Frame(0x221, {}));
  EXPECT_EQ(d3.version(), ProtocolVersion::kV2);
}

}  // namespace
}  // namespace intentnav::can::agilex
