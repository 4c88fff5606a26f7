// Go2SportClient: the Unitree Go2 sport service (default "sport"). Move is sent no-reply
// and must be re-sent continuously (the robot stops when Moves stop); mode changes wait
// for the robot's reply. Not thread-safe: use one instance from one thread.
#pragma once

#include <string>

#include "intentnav/dds/participant.h"
#include "intentnav/dds/request_client.h"
#include "intentnav/dds/velocity_client.h"

namespace intentnav::dds {

class Go2SportClient : public VelocityClient {
 public:
  // options.service defaults to "sport".
  Status Open(const Participant& participant, const RequestClientOptions& options = {});

  // api 1008, parameter {"x":vx,"y":vy,"z":vyaw}, noreply. kNonFinite for NaN/inf.
  Status Move(double vx, double vy, double vyaw);
  // These wait for the reply (RequestClientOptions::timeout_s).
  Status StopMove();       // 1003
  Status BalanceStand();   // 1002
  Status StandUp();        // 1004
  Status StandDown();      // 1005
  Status RecoveryStand();  // 1006
  Status Damp();           // 1001

  Status SendVelocity(double vx, double vy, double wz) override { return Move(vx, vy, wz); }
  // StopMove without waiting for the reply.
  Status SendStop() override;
  const char* name() const override { return "go2_sport"; }

  // The JSON Move sends, e.g. {"x":0.5,"y":0.0,"z":-0.25}.
  static std::string MoveParameter(double vx, double vy, double vyaw);
  RequestClient& client() { return client_; }

 private:
  RequestClient client_;
};

}  // namespace intentnav::dds
