#include "intentnav/sim/dds_robots/simulated_unitree_robot.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "dds_util.h"
#include "intentnav/dds/ros_conversions.h"
#include "intentnav/dds/unitree_api.h"
#include "unitree_api.h"

namespace intentnav::dds {
namespace {

constexpr double kForever = std::numeric_limits<double>::infinity();

bool FiniteNumber(const nlohmann::json& j) {
  return j.is_number() && std::isfinite(j.get<double>());
}

// Parses without exceptions: a discarded value marks malformed text.
nlohmann::json ParseObject(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return nlohmann::json(nlohmann::json::value_t::discarded);
  return j;
}

}  // namespace

SimulatedUnitreeRobot::~SimulatedUnitreeRobot() { Stop(); }

Status SimulatedUnitreeRobot::Open(const Participant& participant,
                                   const SimulatedUnitreeRobotOptions& options) {
  if (!participant.is_open()) return Status(StatusCode::kNotReady, "participant is not open");
  if (running_) return Status(StatusCode::kNotReady, "robot is running; Stop() first");
  INTENTNAV_RETURN_IF_ERROR(unitree::ValidateServiceName(options.service));
  if (!std::isfinite(options.go2_move_hold_s) || !std::isfinite(options.x0) ||
      !std::isfinite(options.y0) || !std::isfinite(options.yaw0)) {
    return Status(StatusCode::kNonFinite, "robot options hold a non-finite value");
  }
  if (options.request_log_capacity == 0) {
    return Status(StatusCode::kInvalidArgument, "request_log_capacity must be > 0");
  }
  if (options.publish_odometry && !(options.odometry_period_s > 0.0)) {
    return Status(StatusCode::kInvalidArgument, "odometry_period_s must be > 0");
  }
  const dds_entity_t p = participant.handle();
  Entity req_topic, resp_topic, reader, writer;
  INTENTNAV_RETURN_IF_ERROR(internal::CreateTopic(
      p, &unitree_api_msg_dds__Request__desc, unitree::RequestTopic(options.service), &req_topic));
  INTENTNAV_RETURN_IF_ERROR(internal::CreateTopic(p, &unitree_api_msg_dds__Response__desc,
                                                  unitree::ResponseTopic(options.service),
                                                  &resp_topic));
  // Deep request queue: a test may stream for a while before polling.
  INTENTNAV_RETURN_IF_ERROR(
      internal::CreateReader(p, req_topic, internal::EndpointQos{true, 256}, &reader));
  INTENTNAV_RETURN_IF_ERROR(
      internal::CreateWriter(p, resp_topic, internal::EndpointQos{true, 32}, &writer));
  if (options.publish_odometry) {
    INTENTNAV_RETURN_IF_ERROR(odometry_.Open(participant, options.odometry_topic));
  }
  std::lock_guard<std::mutex> lock(mu_);
  request_reader_ = Entity();
  response_writer_ = Entity();
  request_topic_ = std::move(req_topic);
  response_topic_ = std::move(resp_topic);
  request_reader_ = std::move(reader);
  response_writer_ = std::move(writer);
  options_ = options;
  state_ = SimulatedRobotState{};
  state_.x = options.x0;
  state_.y = options.y0;
  state_.yaw = options.yaw0;
  log_.clear();
  started_time_ = false;
  last_odometry_ = -1e300;
  return Status::Ok();
}

void SimulatedUnitreeRobot::IntegrateTo(double now) {
  SimulatedRobotState& s = state_;
  const double end = std::min(now, s.command_expires);
  const double dt = end - s.time;
  if (dt > 0.0) {
    // Exact for a constant body twist: the body velocity rotates with the heading.
    const double a = s.yaw;
    const double w = s.cmd_wz;
    if (std::fabs(w) < 1e-9) {
      s.x += (s.cmd_vx * std::cos(a) - s.cmd_vy * std::sin(a)) * dt;
      s.y += (s.cmd_vx * std::sin(a) + s.cmd_vy * std::cos(a)) * dt;
    } else {
      const double b = a + w * dt;
      s.x += (s.cmd_vx * (std::sin(b) - std::sin(a)) + s.cmd_vy * (std::cos(b) - std::cos(a))) / w;
      s.y += (s.cmd_vx * (std::cos(a) - std::cos(b)) + s.cmd_vy * (std::sin(b) - std::sin(a))) / w;
    }
    s.yaw = std::remainder(a + w * dt, 2.0 * M_PI);
  }
  const bool active = now < s.command_expires;
  s.vx = active ? s.cmd_vx : 0.0;
  s.vy = active ? s.cmd_vy : 0.0;
  s.wz = active ? s.cmd_wz : 0.0;
  s.time = now;
}

void SimulatedUnitreeRobot::Command(double vx, double vy, double wz, double hold_s) {
  state_.cmd_vx = vx;
  state_.cmd_vy = vy;
  state_.cmd_wz = wz;
  const bool zero = vx == 0.0 && vy == 0.0 && wz == 0.0;
  state_.command_expires = zero ? state_.time : (hold_s > 0.0 ? state_.time + hold_s : kForever);
  if (zero) {
    state_.cmd_vx = state_.cmd_vy = state_.cmd_wz = 0.0;
  }
  const bool active = !zero;
  state_.vx = active ? vx : 0.0;
  state_.vy = active ? vy : 0.0;
  state_.wz = active ? wz : 0.0;
}

int32_t SimulatedUnitreeRobot::ExecuteGo2(const SimulatedRequest& r) {
  switch (r.api_id) {
    case unitree::kGo2Move: {
      const nlohmann::json j = ParseObject(r.parameter);
      if (j.is_discarded() || !j.contains("x") || !j.contains("y") || !j.contains("z") ||
          !FiniteNumber(j["x"]) || !FiniteNumber(j["y"]) || !FiniteNumber(j["z"])) {
        return unitree::kErrBadParameter;
      }
      const double vx = j["x"].get<double>(), vy = j["y"].get<double>(), wz = j["z"].get<double>();
      Command(vx, vy, wz, options_.go2_move_hold_s);
      if (vx == 0.0 && vy == 0.0 && wz == 0.0) {
        ++state_.stop_requests;
        state_.last_stop_time = r.received_time;
      } else {
        ++state_.move_requests;
      }
      return 0;
    }
    case unitree::kGo2StopMove:
      Command(0.0, 0.0, 0.0, 0.0);
      ++state_.stop_requests;
      state_.last_stop_time = r.received_time;
      return 0;
    case unitree::kGo2BalanceStand:
      state_.mode = "balance_stand";
      return 0;
    case unitree::kGo2StandUp:
    case unitree::kGo2StandDown:
    case unitree::kGo2RecoveryStand:
    case unitree::kGo2Damp: {
      // Posture changes stop the robot where it is.
      Command(0, 0, 0, 0);
      state_.mode = r.api_id == unitree::kGo2StandUp         ? "stand_up"
                    : r.api_id == unitree::kGo2StandDown     ? "stand_down"
                    : r.api_id == unitree::kGo2RecoveryStand ? "recovery_stand"
                                                             : "damp";
      return 0;
    }
    default:
      return unitree::kErrApiNotImplemented;
  }
}

int32_t SimulatedUnitreeRobot::ExecuteG1(const SimulatedRequest& r) {
  if (r.api_id == unitree::kG1SetVelocity) {
    const nlohmann::json j = ParseObject(r.parameter);
    if (j.is_discarded() || !j.contains("velocity")) return unitree::kErrBadParameter;
    const nlohmann::json& v = j["velocity"];
    if (!v.is_array() || v.size() != 3 || !FiniteNumber(v[0]) || !FiniteNumber(v[1]) ||
        !FiniteNumber(v[2])) {
      return unitree::kErrBadParameter;
    }
    double duration = 1.0;  // the SDK's default
    if (j.contains("duration")) {
      if (!FiniteNumber(j["duration"]) || j["duration"].get<double>() < 0.0) {
        return unitree::kErrBadParameter;
      }
      duration = j["duration"].get<double>();
    }
    const double vx = v[0].get<double>(), vy = v[1].get<double>(), wz = v[2].get<double>();
    Command(vx, vy, wz, duration);
    if (vx == 0.0 && vy == 0.0 && wz == 0.0) {
      ++state_.stop_requests;
      state_.last_stop_time = r.received_time;
    } else {
      ++state_.move_requests;
    }
    return 0;
  }
  if (r.api_id == unitree::kG1SetFsmId) {
    const nlohmann::json j = ParseObject(r.parameter);
    if (j.is_discarded() || !j.contains("data") || !j["data"].is_number_integer()) {
      return unitree::kErrBadParameter;
    }
    state_.fsm_id = j["data"].get<int>();
    return 0;
  }
  return unitree::kErrApiNotImplemented;
}

int32_t SimulatedUnitreeRobot::Execute(SimulatedRequest* r) {
  ++state_.requests;
  const int32_t code = options_.flavor == UnitreeFlavor::kGo2 ? ExecuteGo2(*r) : ExecuteG1(*r);
  if (code == unitree::kErrBadParameter) ++state_.malformed_requests;
  if (code == unitree::kErrApiNotImplemented) ++state_.unknown_api_requests;
  r->reply_code = code;
  return code;
}

Status SimulatedUnitreeRobot::Reply(const SimulatedRequest& r, int32_t code,
                                    const std::string& data) {
  unitree_api_msg_dds__Response_ msg{};
  msg.header.identity.id = r.id;
  msg.header.identity.api_id = r.api_id;
  msg.header.status.code = code;
  msg.data = const_cast<char*>(data.c_str());  // read-only by dds_write
  const dds_return_t rc = dds_write(response_writer_.get(), &msg);
  if (rc < 0) return internal::DdsError(rc, "dds_write(Response_)");
  ++state_.replies_sent;
  return Status::Ok();
}

Status SimulatedUnitreeRobot::Poll(double now) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!request_reader_.valid()) return Status(StatusCode::kNotReady, "robot is not open");
  if (!std::isfinite(now)) return Status(StatusCode::kNonFinite, "time is not finite");
  if (!started_time_) {
    state_.time = now;
    state_.command_expires = now;
    started_time_ = true;
  }
  if (now < state_.time) {
    return Status(StatusCode::kTimeBackwards,
                  "robot time " + std::to_string(now) + " s before " + std::to_string(state_.time));
  }
  IntegrateTo(now);
  Status result;
  INTENTNAV_RETURN_IF_ERROR(internal::TakeAll<unitree_api_msg_dds__Request_>(
      request_reader_.get(), "Request_", [&](const unitree_api_msg_dds__Request_& m) {
        SimulatedRequest r;
        r.id = m.header.identity.id;
        r.api_id = m.header.identity.api_id;
        r.parameter = m.parameter != nullptr ? m.parameter : "";
        r.noreply = m.header.policy.noreply;
        r.received_time = now;
        const int32_t code = Execute(&r);
        if (!r.noreply) {
          const std::string data = code == 0 ? "" : "rejected api " + std::to_string(r.api_id);
          Status s = Reply(r, code, data);
          if (!s.ok()) result = s;
        }
        if (log_.size() >= options_.request_log_capacity) {
          // Drop the oldest quarter at once: amortised O(1) per request.
          log_.erase(log_.begin(), log_.begin() + static_cast<std::ptrdiff_t>(
                                                      std::max<std::size_t>(1, log_.size() / 4)));
        }
        log_.push_back(std::move(r));
      }));
  if (options_.publish_odometry && now - last_odometry_ >= options_.odometry_period_s) {
    Odometry o;
    o.stamp = now;
    o.frame_id = options_.odometry_frame_id;
    o.child_frame_id = options_.odometry_child_frame_id;
    o.x = state_.x;
    o.y = state_.y;
    o.orientation = YawToQuaternion(state_.yaw);
    o.twist.vx = state_.vx;
    o.twist.vy = state_.vy;
    o.twist.wz = state_.wz;
    Status s = odometry_.Publish(o);
    if (!s.ok()) result = s;
    last_odometry_ = now;
  }
  return result;
}

Status SimulatedUnitreeRobot::Start(double period_s) {
  return Start(period_s, std::chrono::steady_clock::now());
}

Status SimulatedUnitreeRobot::Start(double period_s, std::chrono::steady_clock::time_point epoch) {
  if (!(period_s > 0.0) || !std::isfinite(period_s)) {
    return Status(StatusCode::kInvalidArgument, "period_s must be finite and > 0");
  }
  if (running_) return Status(StatusCode::kNotReady, "robot is already running");
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!request_reader_.valid()) return Status(StatusCode::kNotReady, "robot is not open");
  }
  running_ = true;
  thread_ = std::thread([this, period_s, epoch] {
    while (running_) {
      const double now =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch).count();
      (void)Poll(now);
      std::this_thread::sleep_for(std::chrono::duration<double>(period_s));
    }
  });
  return Status::Ok();
}

void SimulatedUnitreeRobot::Stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

SimulatedRobotState SimulatedUnitreeRobot::state() const {
  std::lock_guard<std::mutex> lock(mu_);
  return state_;
}

std::vector<SimulatedRequest> SimulatedUnitreeRobot::requests() const {
  std::lock_guard<std::mutex> lock(mu_);
  return log_;
}

uint32_t SimulatedUnitreeRobot::response_matched_readers() const {
  std::lock_guard<std::mutex> lock(mu_);
  return internal::MatchedReaders(response_writer_.get());
}

}  // namespace intentnav::dds
