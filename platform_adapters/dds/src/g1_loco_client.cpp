#include "intentnav/dds/g1_loco_client.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "intentnav/dds/unitree_api.h"

namespace intentnav::dds {

Status G1LocoClient::Open(const Participant& participant, const G1LocoClientOptions& options) {
  if (!std::isfinite(options.default_duration_s) || options.default_duration_s < 0.0) {
    return Status(StatusCode::kInvalidArgument, "default_duration_s must be finite and >= 0");
  }
  INTENTNAV_RETURN_IF_ERROR(client_.Open(participant, options.request));
  options_ = options;
  return Status::Ok();
}

std::string G1LocoClient::SetVelocityParameter(double vx, double vy, double omega,
                                               double duration) {
  // Ordered as the SDK writes it: velocity, then duration.
  nlohmann::ordered_json j;
  j["velocity"] = {vx, vy, omega};
  j["duration"] = duration;
  return j.dump();
}

Status G1LocoClient::SetVelocity(double vx, double vy, double omega, double duration) {
  if (!std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(omega) ||
      !std::isfinite(duration)) {
    return Status(StatusCode::kNonFinite, "SetVelocity argument is not finite");
  }
  const double d = duration < 0.0 ? options_.default_duration_s : duration;
  const std::string parameter = SetVelocityParameter(vx, vy, omega, d);
  if (options_.velocity_wait_reply) return client_.Call(unitree::kG1SetVelocity, parameter);
  return client_.Send(unitree::kG1SetVelocity, parameter, /*noreply=*/true);
}

Status G1LocoClient::SetFsmId(int fsm_id) {
  nlohmann::ordered_json j;
  j["data"] = fsm_id;
  return client_.Call(unitree::kG1SetFsmId, j.dump());
}

Status G1LocoClient::StopMove() { return SetVelocity(0.0, 0.0, 0.0); }

}  // namespace intentnav::dds
