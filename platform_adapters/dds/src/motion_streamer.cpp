#include "intentnav/dds/motion_streamer.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace intentnav::dds {
namespace {

bool PositiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

double Clamp(double v, double limit) { return std::max(-limit, std::min(limit, v)); }

}  // namespace

Status MotionStreamer::Init(std::unique_ptr<VelocityClient> client,
                            const MotionStreamerOptions& options) {
  if (!client) return Status(StatusCode::kNullArgument, "client is null");
  if (!PositiveFinite(options.rate_hz)) {
    return Status(StatusCode::kInvalidArgument, "rate_hz must be finite and > 0");
  }
  if (!PositiveFinite(options.watchdog_s)) {
    return Status(StatusCode::kInvalidArgument, "watchdog_s must be finite and > 0");
  }
  if (!PositiveFinite(options.max_vx) || !PositiveFinite(options.max_vy) ||
      !PositiveFinite(options.max_wz)) {
    return Status(StatusCode::kInvalidArgument, "velocity limits must be finite and > 0");
  }
  client_ = std::move(client);
  options_ = options;
  stats_ = MotionStreamerStats{};
  vx_ = vy_ = wz_ = 0.0;
  last_time_ = -1e300;
  streaming_ = stop_pending_ = false;
  return Status::Ok();
}

Status MotionStreamer::CheckTime(double now) {
  if (!client_) return Status(StatusCode::kNotReady, "streamer is not initialised");
  if (!std::isfinite(now)) return Status(StatusCode::kNonFinite, "time is not finite");
  if (now < last_time_) {
    return Status(StatusCode::kTimeBackwards,
                  "time " + std::to_string(now) + " s before " + std::to_string(last_time_) + " s");
  }
  return Status::Ok();
}

Status MotionStreamer::SetTarget(double vx, double vy, double wz, double now) {
  INTENTNAV_RETURN_IF_ERROR(CheckTime(now));
  if (!std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(wz)) {
    return Status(StatusCode::kNonFinite, "velocity target is not finite");
  }
  last_time_ = now;
  vx_ = Clamp(vx, options_.max_vx);
  vy_ = Clamp(vy, options_.max_vy);
  wz_ = Clamp(wz, options_.max_wz);
  stats_.last_target_time = now;
  const bool zero = vx_ == 0.0 && vy_ == 0.0 && wz_ == 0.0;
  if (zero) {
    if (streaming_) {
      stop_pending_ = true;
      next_send_ = now;
    }
    streaming_ = false;
  } else if (!streaming_) {
    // A new motion goes out on the next Tick, not one period later.
    streaming_ = true;
    stop_pending_ = false;
    next_send_ = now;
  }
  return Status::Ok();
}

Status MotionStreamer::SendStopNow(double now) {
  streaming_ = false;
  Status s = client_->SendStop();
  if (!s.ok()) {
    // A stop must get through: retry once per period until it does (or a new target).
    ++stats_.send_errors;
    stop_pending_ = true;
    next_send_ = now + 1.0 / options_.rate_hz;
    return s;
  }
  stop_pending_ = false;
  stats_.last_stop_sent_time = now;
  ++stats_.stops_sent;
  return s;
}

Status MotionStreamer::Tick(double now) {
  INTENTNAV_RETURN_IF_ERROR(CheckTime(now));
  last_time_ = now;
  if (streaming_ && now - stats_.last_target_time > options_.watchdog_s) {
    ++stats_.watchdog_stops;
    vx_ = vy_ = wz_ = 0.0;
    return SendStopNow(now);
  }
  if (stop_pending_) return now < next_send_ ? Status::Ok() : SendStopNow(now);
  if (!streaming_ || now < next_send_) return Status::Ok();
  const double period = 1.0 / options_.rate_hz;
  // Keep the cadence; after a stall restart it instead of bursting to catch up.
  next_send_ += period;
  if (next_send_ <= now) next_send_ = now + period;
  ++stats_.velocity_sent;
  Status s = client_->SendVelocity(vx_, vy_, wz_);
  if (!s.ok()) ++stats_.send_errors;
  return s;
}

Status MotionStreamer::Stop(double now) {
  INTENTNAV_RETURN_IF_ERROR(CheckTime(now));
  last_time_ = now;
  vx_ = vy_ = wz_ = 0.0;
  return SendStopNow(now);
}

}  // namespace intentnav::dds
