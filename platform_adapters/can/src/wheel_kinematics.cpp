#include "intentnav/can/wheel_kinematics.h"

#include <cmath>
#include <string>

namespace intentnav::can {
namespace {

Status Positive(double v, const char* field) {
  if (!std::isfinite(v) || v <= 0.0) {
    return Status(StatusCode::kInvalidArgument, std::string("wheel kinematics: ") + field +
                                                    " must be finite and > 0, got " +
                                                    std::to_string(v));
  }
  return Status::Ok();
}

Status Finite(double v, const char* field) {
  if (!std::isfinite(v)) {
    return Status(StatusCode::kInvalidArgument,
                  std::string("wheel kinematics: ") + field + " is not finite");
  }
  return Status::Ok();
}

template <std::size_t N>
Status Signs(const std::array<int, N>& signs) {
  for (std::size_t i = 0; i < N; ++i) {
    if (signs[i] != 1 && signs[i] != -1) {
      return Status(StatusCode::kInvalidArgument, "wheel kinematics: signs[" + std::to_string(i) +
                                                      "] must be +1 or -1, got " +
                                                      std::to_string(signs[i]));
    }
  }
  return Status::Ok();
}

template <std::size_t N>
Status FiniteWheels(const std::array<double, N>& w) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!std::isfinite(w[i])) {
      return Status(StatusCode::kInvalidArgument,
                    "wheel kinematics: wheel speed " + std::to_string(i) + " is not finite");
    }
  }
  return Status::Ok();
}

Status FiniteTwist(const BodyTwist& t) {
  INTENTNAV_RETURN_IF_ERROR(Finite(t.vx, "twist.vx"));
  INTENTNAV_RETURN_IF_ERROR(Finite(t.vy, "twist.vy"));
  return Finite(t.wz, "twist.wz");
}

double WrapPi(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

}  // namespace

Status DiffDriveKinematics::Validate() const {
  INTENTNAV_RETURN_IF_ERROR(Positive(p_.track_width, "track_width"));
  INTENTNAV_RETURN_IF_ERROR(Positive(p_.wheel_radius, "wheel_radius"));
  INTENTNAV_RETURN_IF_ERROR(Positive(p_.effective_track_factor, "effective_track_factor"));
  return Signs(p_.signs);
}

Status DiffDriveKinematics::Inverse(const BodyTwist& t, std::array<double, 2>* wheels) const {
  if (wheels == nullptr) return Status(StatusCode::kNullArgument, "wheel kinematics: null out");
  INTENTNAV_RETURN_IF_ERROR(Validate());
  INTENTNAV_RETURN_IF_ERROR(FiniteTwist(t));
  const double half = 0.5 * effective_track();
  (*wheels)[0] = p_.signs[0] * (t.vx - half * t.wz) / p_.wheel_radius;
  (*wheels)[1] = p_.signs[1] * (t.vx + half * t.wz) / p_.wheel_radius;
  return Status::Ok();
}

Status DiffDriveKinematics::Forward(const std::array<double, 2>& w, BodyTwist* t) const {
  if (t == nullptr) return Status(StatusCode::kNullArgument, "wheel kinematics: null out");
  INTENTNAV_RETURN_IF_ERROR(Validate());
  INTENTNAV_RETURN_IF_ERROR(FiniteWheels(w));
  const double vl = p_.signs[0] * w[0] * p_.wheel_radius;
  const double vr = p_.signs[1] * w[1] * p_.wheel_radius;
  t->vx = 0.5 * (vl + vr);
  t->vy = 0.0;
  t->wz = (vr - vl) / effective_track();
  return Status::Ok();
}

Status MecanumKinematics::Validate() const {
  INTENTNAV_RETURN_IF_ERROR(Positive(p_.lx, "lx"));
  INTENTNAV_RETURN_IF_ERROR(Positive(p_.ly, "ly"));
  INTENTNAV_RETURN_IF_ERROR(Positive(p_.wheel_radius, "wheel_radius"));
  return Signs(p_.signs);
}

Status MecanumKinematics::Inverse(const BodyTwist& t, std::array<double, 4>* wheels) const {
  if (wheels == nullptr) return Status(StatusCode::kNullArgument, "wheel kinematics: null out");
  INTENTNAV_RETURN_IF_ERROR(Validate());
  INTENTNAV_RETURN_IF_ERROR(FiniteTwist(t));
  const double k = p_.lx + p_.ly, r = p_.wheel_radius;
  (*wheels)[kFrontLeft] = p_.signs[kFrontLeft] * (t.vx - t.vy - k * t.wz) / r;
  (*wheels)[kFrontRight] = p_.signs[kFrontRight] * (t.vx + t.vy + k * t.wz) / r;
  (*wheels)[kRearLeft] = p_.signs[kRearLeft] * (t.vx + t.vy - k * t.wz) / r;
  (*wheels)[kRearRight] = p_.signs[kRearRight] * (t.vx - t.vy + k * t.wz) / r;
  return Status::Ok();
}

Status MecanumKinematics::Forward(const std::array<double, 4>& w, BodyTwist* t) const {
  if (t == nullptr) return Status(StatusCode::kNullArgument, "wheel kinematics: null out");
  INTENTNAV_RETURN_IF_ERROR(Validate());
  INTENTNAV_RETURN_IF_ERROR(FiniteWheels(w));
  const double k = p_.lx + p_.ly, r = p_.wheel_radius;
  const double fl = p_.signs[kFrontLeft] * w[kFrontLeft];
  const double fr = p_.signs[kFrontRight] * w[kFrontRight];
  const double rl = p_.signs[kRearLeft] * w[kRearLeft];
  const double rr = p_.signs[kRearRight] * w[kRearRight];
  // The inverse Jacobian's columns are orthogonal, so J^T J = diag(4, 4, 4k^2)/r^2 and the
  // least-squares solution (J^T J)^-1 J^T w is these three sums.
  t->vx = r * (fl + fr + rl + rr) / 4.0;
  t->vy = r * (-fl + fr + rl - rr) / 4.0;
  t->wz = r * (-fl + fr - rl + rr) / (4.0 * k);
  return Status::Ok();
}

Status WheelOdometry::IntegrateTwist(const BodyTwist& t, double dt) {
  INTENTNAV_RETURN_IF_ERROR(FiniteTwist(t));
  if (!std::isfinite(dt) || dt < 0.0) {
    return Status(StatusCode::kInvalidArgument,
                  "wheel odometry: dt must be finite and >= 0, got " + std::to_string(dt));
  }
  return Step(t.vx * dt, t.vy * dt, t.wz * dt);
}

Status WheelOdometry::IntegrateWheelDistances(double dl, double dr, double effective_track) {
  INTENTNAV_RETURN_IF_ERROR(Finite(dl, "d_left"));
  INTENTNAV_RETURN_IF_ERROR(Finite(dr, "d_right"));
  INTENTNAV_RETURN_IF_ERROR(Positive(effective_track, "effective_track"));
  return Step(0.5 * (dl + dr), 0.0, (dr - dl) / effective_track);
}

Status WheelOdometry::Step(double forward, double lateral, double dyaw) {
  const double mid = pose_.yaw + 0.5 * dyaw;
  const double c = std::cos(mid), s = std::sin(mid);
  pose_.x += c * forward - s * lateral;
  pose_.y += s * forward + c * lateral;
  pose_.yaw = WrapPi(pose_.yaw + dyaw);
  return Status::Ok();
}

}  // namespace intentnav::can
