// G1LocoClient: the Unitree G1 humanoid's loco service. Current firmware serves it as
// "sport", older firmware as "loco" (a wrong name shows up as error 3102), so the service
// name is an option. SetVelocity holds for `duration` seconds on the robot.
// Not thread-safe: use one instance from one thread.
#pragma once

#include <string>

#include "intentnav/dds/participant.h"
#include "intentnav/dds/request_client.h"
#include "intentnav/dds/velocity_client.h"

namespace intentnav::dds {

struct G1LocoClientOptions {
  RequestClientOptions request;  // request.service: "sport" (default) or "loco"
  double default_duration_s = 1.0;
  // SetVelocity is streamed, so by default it does not wait for the reply (noreply).
  bool velocity_wait_reply = false;
};

class G1LocoClient : public VelocityClient {
 public:
  Status Open(const Participant& participant, const G1LocoClientOptions& options = {});

  // api 7105, {"velocity":[vx,vy,omega],"duration":d}; duration < 0 → default_duration_s.
  // kNonFinite for NaN/inf.
  Status SetVelocity(double vx, double vy, double omega, double duration = -1.0);
  // api 7101, {"data":fsm_id}; waits for the reply.
  Status SetFsmId(int fsm_id);
  // SetVelocity(0, 0, 0).
  Status StopMove();

  Status SendVelocity(double vx, double vy, double wz) override { return SetVelocity(vx, vy, wz); }
  Status SendStop() override { return StopMove(); }
  const char* name() const override { return "g1_loco"; }

  static std::string SetVelocityParameter(double vx, double vy, double omega, double duration);
  RequestClient& client() { return client_; }

 private:
  G1LocoClientOptions options_;
  RequestClient client_;
};

}  // namespace intentnav::dds
