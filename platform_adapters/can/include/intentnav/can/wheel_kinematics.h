// Wheel kinematics for the CAN bases: differential / skid-steer and 4-wheel mecanum, inverse
// (body twist -> wheel angular speeds) and forward (wheel speeds -> body twist), plus planar
// odometry. Body frame: x forward, y left, z up (REP-103); SI units (m, rad, s).
// Wheel speeds are motor-side: each wheel's value is multiplied by its configured sign so
// mirror-mounted motors (which must spin "backwards" to roll forward) need no special casing.
#pragma once

#include <array>

#include "intentnav/core/status.h"

namespace intentnav::can {

struct BodyTwist {
  double vx = 0.0;  // m/s, forward
  double vy = 0.0;  // m/s, left
  double wz = 0.0;  // rad/s, counter-clockwise
};

struct DiffDriveParams {
  double track_width = 0.5;   // m, distance between left and right wheel contact lines
  double wheel_radius = 0.1;  // m
  // Skid-steer: the effective track is larger than the geometric one because the wheels slip
  // sideways while turning; 1.0 for a true differential drive, typically 1.2-2.0 for skid.
  double effective_track_factor = 1.0;
  std::array<int, 2> signs{1, 1};  // left, right: +1 or -1
};

class DiffDriveKinematics {
 public:
  explicit DiffDriveKinematics(const DiffDriveParams& params = {}) : p_(params) {}
  // kInvalidArgument naming the field for non-positive/non-finite geometry or a bad sign.
  Status Validate() const;
  double effective_track() const { return p_.track_width * p_.effective_track_factor; }
  const DiffDriveParams& params() const { return p_; }

  // vy is not achievable: a non-zero twist.vy is ignored (the caller owns the holonomy check).
  // wheels = {left, right} in rad/s.
  Status Inverse(const BodyTwist& twist, std::array<double, 2>* wheels) const;
  Status Forward(const std::array<double, 2>& wheels, BodyTwist* twist) const;

 private:
  DiffDriveParams p_;
};

struct MecanumParams {
  double lx = 0.25;  // m, half wheelbase (centre to front axle)
  double ly = 0.25;  // m, half track (centre to wheel contact line)
  double wheel_radius = 0.05;
  std::array<int, 4> signs{1, 1, 1, 1};  // FL, FR, RL, RR: +1 or -1
};

enum MecanumWheel : int { kFrontLeft = 0, kFrontRight = 1, kRearLeft = 2, kRearRight = 3 };

class MecanumKinematics {
 public:
  explicit MecanumKinematics(const MecanumParams& params = {}) : p_(params) {}
  Status Validate() const;
  const MecanumParams& params() const { return p_; }

  // wheels = {FL, FR, RL, RR} rad/s, with k = lx + ly:
  // FL = (vx - vy - k wz)/r, FR = (vx + vy + k wz)/r, RL = (vx + vy - k wz)/r,
  // RR = (vx - vy + k wz)/r (then times the per-wheel sign).
  Status Inverse(const BodyTwist& twist, std::array<double, 4>* wheels) const;
  // Least squares over the 4 wheels (4 equations, 3 unknowns): wheel-speed disagreement
  // (slip, encoder noise) is averaged instead of one wheel dominating.
  Status Forward(const std::array<double, 4>& wheels, BodyTwist* twist) const;

 private:
  MecanumParams p_;
};

struct Pose2 {
  double x = 0.0, y = 0.0;  // m
  double yaw = 0.0;         // rad, wrapped to (-pi, pi]
};

// Dead-reckoning in the odometry frame with midpoint (second-order) integration: each step
// moves along the heading at the middle of the step, which is exact in direction for a
// constant-curvature arc and only shortens the chord by O((wz dt)^2).
class WheelOdometry {
 public:
  void Reset(const Pose2& pose = {}) { pose_ = pose; }
  const Pose2& pose() const { return pose_; }

  // Integrates a body twist held for dt seconds; kInvalidArgument for dt < 0 or non-finite.
  Status IntegrateTwist(const BodyTwist& twist, double dt);
  // Differential drive: left/right wheel travel increments (m) since the previous call.
  Status IntegrateWheelDistances(double d_left, double d_right, double effective_track);

 private:
  Status Step(double forward, double lateral, double dyaw);
  Pose2 pose_;
};

}  // namespace intentnav::can
