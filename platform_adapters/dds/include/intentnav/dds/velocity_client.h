// VelocityClient: what MotionStreamer needs from a robot's motion service: send a body
// twist, send a stop. Go2SportClient and G1LocoClient implement it.
#pragma once

#include "intentnav/core/status.h"

namespace intentnav::dds {

class VelocityClient {
 public:
  virtual ~VelocityClient() = default;
  // Body frame: vx forward, vy left (m/s), wz counter-clockwise (rad/s). Must not block.
  virtual Status SendVelocity(double vx, double vy, double wz) = 0;
  // Stops the body; must not block on a reply (called from control loops).
  virtual Status SendStop() = 0;
  virtual const char* name() const = 0;
};

}  // namespace intentnav::dds
