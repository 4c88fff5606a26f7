#include "intentnav/dds/go2_sport_client.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "intentnav/dds/unitree_api.h"

namespace intentnav::dds {

Status Go2SportClient::Open(const Participant& participant, const RequestClientOptions& options) {
  return client_.Open(participant, options);
}

std::string Go2SportClient::MoveParameter(double vx, double vy, double vyaw) {
  nlohmann::ordered_json j;
  j["x"] = vx;
  j["y"] = vy;
  j["z"] = vyaw;
  return j.dump();
}

Status Go2SportClient::Move(double vx, double vy, double vyaw) {
  if (!std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(vyaw)) {
    return Status(StatusCode::kNonFinite, "Move velocity is not finite");
  }
  return client_.Send(unitree::kGo2Move, MoveParameter(vx, vy, vyaw), /*noreply=*/true);
}

Status Go2SportClient::StopMove() { return client_.Call(unitree::kGo2StopMove, ""); }
Status Go2SportClient::BalanceStand() { return client_.Call(unitree::kGo2BalanceStand, ""); }
Status Go2SportClient::StandUp() { return client_.Call(unitree::kGo2StandUp, ""); }
Status Go2SportClient::StandDown() { return client_.Call(unitree::kGo2StandDown, ""); }
Status Go2SportClient::RecoveryStand() { return client_.Call(unitree::kGo2RecoveryStand, ""); }
Status Go2SportClient::Damp() { return client_.Call(unitree::kGo2Damp, ""); }

Status Go2SportClient::SendStop() {
  // Reply requested as the SDK does; the reply is dropped from the bounded buffer later.
  return client_.Send(unitree::kGo2StopMove, "", /*noreply=*/false);
}

}  // namespace intentnav::dds
