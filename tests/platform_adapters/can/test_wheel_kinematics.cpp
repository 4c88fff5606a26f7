#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "intentnav/can/wheel_kinematics.h"

namespace intentnav::can {
namespace {

TEST(WheelKinematics, DiffInverseThenForwardIsIdentity) {
  DiffDriveParams p;
  p.track_width = 0.58;
  p.wheel_radius = 0.165;
  p.effective_track_factor = 1.4;  // skid-steer
  p.signs = {1, -1};               // right motor mirror-mounted
  DiffDriveKinematics k(p);
  ASSERT_TRUE(k.Validate().ok());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 200; ++i) {
    const BodyTwist t{u(rng), 0.0, u(rng)};
    std::array<double, 2> w{};
    ASSERT_TRUE(k.Inverse(t, &w).ok());
    BodyTwist back;
    ASSERT_TRUE(k.Forward(w, &back).ok());
    EXPECT_NEAR(back.vx, t.vx, 1e-12);
    EXPECT_NEAR(back.wz, t.wz, 1e-12);
    EXPECT_EQ(back.vy, 0.0);
  }
}

TEST(WheelKinematics, DiffAnalyticCasesAndSigns) {
  DiffDriveParams p;
  p.track_width = 0.5;
  p.wheel_radius = 0.1;
  DiffDriveKinematics k(p);
  std::array<double, 2> w{};
  ASSERT_TRUE(k.Inverse({1.0, 0.0, 0.0}, &w).ok());
  EXPECT_DOUBLE_EQ(w[0], 10.0);
  EXPECT_DOUBLE_EQ(w[1], 10.0);
  ASSERT_TRUE(k.Inverse({0.0, 0.0, 2.0}, &w).ok());  // spin in place CCW: right forward
  EXPECT_DOUBLE_EQ(w[0], -5.0);
  EXPECT_DOUBLE_EQ(w[1], 5.0);

  p.effective_track_factor = 2.0;  // skid: twice the wheel speed difference for a turn
  ASSERT_TRUE(DiffDriveKinematics(p).Inverse({0.0, 0.0, 2.0}, &w).ok());
  EXPECT_DOUBLE_EQ(w[1], 10.0);

  p.effective_track_factor = 1.0;
  p.signs = {-1, 1};
  ASSERT_TRUE(DiffDriveKinematics(p).Inverse({1.0, 0.0, 0.0}, &w).ok());
  EXPECT_DOUBLE_EQ(w[0], -10.0);
  EXPECT_DOUBLE_EQ(w[1], 10.0);

  p.signs = {1, 0};
  EXPECT_EQ(DiffDriveKinematics(p).Inverse({1.0, 0.0, 0.0}, &w).code(),
            StatusCode::kInvalidArgument);
  p.signs = {1, 1};
  p.wheel_radius = 0.0;
  Status s = DiffDriveKinematics(p).Validate();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("wheel_radius"), std::string::npos);
  EXPECT_EQ(k.Inverse({std::nan(""), 0.0, 0.0}, &w).code(), StatusCode::kInvalidArgument);
}

MecanumParams Mecanum() {
  MecanumParams p;
  p.lx = 0.2;
  p.ly = 0.15;
  p.wheel_radius = 0.05;
  return p;
}

TEST(WheelKinematics, MecanumInverseThenForwardIsIdentity) {
  MecanumParams p = Mecanum();
  p.signs = {1, -1, 1, -1};  // right side mirror-mounted
  MecanumKinematics k(p);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const BodyTwist t{u(rng), u(rng), u(rng)};
    std::array<double, 4> w{};
    ASSERT_TRUE(k.Inverse(t, &w).ok());
    BodyTwist back;
    ASSERT_TRUE(k.Forward(w, &back).ok());
    EXPECT_NEAR(back.vx, t.vx, 1e-12);
    EXPECT_NEAR(back.vy, t.vy, 1e-12);
    EXPECT_NEAR(back.wz, t.wz, 1e-12);
  }
}

TEST(WheelKinematics, MecanumAnalyticCases) {
  MecanumKinematics k(Mecanum());
  std::array<double, 4> w{};
  // Pure lateral (left): FL and RR backwards, FR and RL forwards.
  ASSERT_TRUE(k.Inverse({0.0, 0.5, 0.0}, &w).ok());
  EXPECT_DOUBLE_EQ(w[kFrontLeft], -10.0);
  EXPECT_DOUBLE_EQ(w[kFrontRight], 10.0);
  EXPECT_DOUBLE_EQ(w[kRearLeft], 10.0);
  EXPECT_DOUBLE_EQ(w[kRearRight], -10.0);
  // Pure CCW rotation: left side backwards, right side forwards, |w| = k wz / r.
  ASSERT_TRUE(k.Inverse({0.0, 0.0, 1.0}, &w).ok());
  const double e = (0.2 + 0.15) / 0.05;
  EXPECT_DOUBLE_EQ(w[kFrontLeft], -e);
  EXPECT_DOUBLE_EQ(w[kFrontRight], e);
  EXPECT_DOUBLE_EQ(w[kRearLeft], -e);
  EXPECT_DOUBLE_EQ(w[kRearRight], e);
  // Mirror-mounted FR flips only that wheel.
  MecanumParams p = Mecanum();
  p.signs = {1, -1, 1, 1};
  ASSERT_TRUE(MecanumKinematics(p).Inverse({0.0, 0.0, 1.0}, &w).ok());
  EXPECT_DOUBLE_EQ(w[kFrontRight], -e);
  EXPECT_DOUBLE_EQ(w[kRearRight], e);
}

TEST(WheelKinematics, MecanumForwardIsLeastSquares) {
  MecanumKinematics k(Mecanum());
  std::array<double, 4> w{};
  ASSERT_TRUE(k.Inverse({0.4, -0.2, 0.3}, &w).ok());
  // One wheel slipping: the estimate is the least-squares fit, so the residual is orthogonal
  // to every column of the inverse Jacobian (normal equations).
  w[kRearLeft] += 2.0;
  BodyTwist t;
  ASSERT_TRUE(k.Forward(w, &t).ok());
  std::array<double, 4> fit{};
  ASSERT_TRUE(k.Inverse(t, &fit).ok());
  const double kk = 0.35;
  const double cols[3][4] = {{1, 1, 1, 1}, {-1, 1, 1, -1}, {-kk, kk, -kk, kk}};
  for (const auto& c : cols) {
    double dot = 0.0;
    for (int i = 0; i < 4; ++i) dot += c[i] * (w[i] - fit[i]);
    EXPECT_NEAR(dot, 0.0, 1e-12);
  }
}

TEST(WheelKinematics, OdometryOfConstantTwistMatchesArc) {
  const double v = 0.8, wz = 0.5, T = 4.0, dt = 0.01;
  WheelOdometry odo;
  for (int i = 0; i < static_cast<int>(T / dt + 0.5); ++i) {
    ASSERT_TRUE(odo.IntegrateTwist({v, 0.0, wz}, dt).ok());
  }
  const double R = v / wz;
  EXPECT_NEAR(odo.pose().x, R * std::sin(wz * T), 1e-5);
  EXPECT_NEAR(odo.pose().y, R * (1.0 - std::cos(wz * T)), 1e-5);
  EXPECT_NEAR(odo.pose().yaw, wz * T, 1e-12);

  // Same arc from left/right wheel increments of a diff drive with track 0.6 m.
  const double track = 0.6;
  WheelOdometry diff;
  for (int i = 0; i < 400; ++i) {
    ASSERT_TRUE(diff.IntegrateWheelDistances((v - 0.5 * track * wz) * dt,
                                             (v + 0.5 * track * wz) * dt, track)
                    .ok());
  }
  EXPECT_NEAR(diff.pose().x, odo.pose().x, 1e-12);
  EXPECT_NEAR(diff.pose().y, odo.pose().y, 1e-12);

  // Holonomic lateral motion at a 90 degree heading moves along -x.
  WheelOdometry lat;
  lat.Reset({1.0, 2.0, M_PI / 2});
  ASSERT_TRUE(lat.IntegrateTwist({0.0, 1.0, 0.0}, 2.0).ok());
  EXPECT_NEAR(lat.pose().x, -1.0, 1e-12);
  EXPECT_NEAR(lat.pose().y, 2.0, 1e-12);

  EXPECT_EQ(odo.IntegrateTwist({v, 0.0, wz}, -0.1).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(diff.IntegrateWheelDistances(0.1, 0.1, 0.0).code(), StatusCode::kInvalidArgument);
}

TEST(WheelKinematics, OdometryYawWraps) {
  WheelOdometry odo;
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(odo.IntegrateTwist({0.0, 0.0, 1.0}, 0.1).ok());
  EXPECT_NEAR(odo.pose().yaw, std::remainder(10.0, 2 * M_PI), 1e-9);
  EXPECT_LE(odo.pose().yaw, M_PI);
  EXPECT_GT(odo.pose().yaw, -M_PI);
}

}  // namespace
}  // namespace intentnav::can
