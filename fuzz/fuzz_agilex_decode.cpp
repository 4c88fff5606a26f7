// AgileX UGV v2 feedback: every decoder on frames built from the fuzz bytes (mostly with
// the protocol's own IDs), the aggregate Decode(), the protocol detector, and the base
// driver's receive path (frames injected on a loopback bus, Poll() on a moving clock).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include "can_frames.h"
#include "fuzz_input.h"
#include "intentnav/can/agilex_base_driver.h"
#include "intentnav/can/agilex_protocol.h"
#include "intentnav/can/loopback_transport.h"

namespace ag = intentnav::can::agilex;
using intentnav::can::CanFrame;

namespace {

const std::vector<uint32_t>& Ids() {
  static const std::vector<uint32_t> ids = {ag::kMotionCommandId,
                                            ag::kLightControlId,
                                            ag::kBrakeId,
                                            ag::kMotionModeId,
                                            ag::kV1MotionStateId,
                                            ag::kSystemStatusId,
                                            ag::kMotionStateId,
                                            ag::kLightStateId,
                                            ag::kRcStateId,
                                            0x251,
                                            0x254,
                                            0x258,
                                            0x259,
                                            0x261,
                                            0x268,
                                            ag::kOdometryId,
                                            ag::kControlModeId,
                                            ag::kFaultClearId,
                                            ag::kSystemStatusId,
                                            ag::kMotionStateId,
                                            ag::kOdometryId};
  return ids;
}

void DecodeAll(const CanFrame& f) {
  ag::MotionState m;
  bool can_mode = false;
  ag::SystemStatus s;
  ag::Odometry o;
  ag::ActuatorHighSpeed a;
  (void)ag::DecodeMotionCommand(f, &m);
  (void)ag::DecodeControlMode(f, &can_mode);
  if (ag::DecodeSystemStatus(f, &s).ok()) {
    (void)ag::ErrorBitNames(s.error_bits);
    (void)ag::VehicleStateName(s.vehicle_state);
    (void)ag::ControlModeName(s.control_mode);
    (void)ag::RcOverride(s);
    // Round trip of the fields the encoder carries.
    ag::SystemStatus back;
    if (!ag::DecodeSystemStatus(ag::EncodeSystemStatus(s), &back).ok()) std::abort();
  }
  if (ag::DecodeMotionState(f, &m).ok()) {
    CanFrame g;
    if (!ag::EncodeMotionState(m, &g).ok()) std::abort();  // decoded values are encodable
  }
  (void)ag::DecodeOdometry(f, &o);
  if (ag::DecodeActuatorHighSpeed(f, &a).ok()) {
    if (a.motor < 1 || a.motor > ag::kMaxActuators) std::abort();
  }
  ag::Feedback fb;
  ag::DecodeResult r;
  (void)ag::Decode(f, &fb, &r);
  (void)ag::Decode(f, &fb, nullptr);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 4096) return 0;
  intentnav::fuzz::FuzzInput in(data, size);
  const uint8_t mode = in.U8();

  intentnav::can::AgilexDriverOptions opt;
  opt.omni = (mode & 1) != 0;
  opt.odometry_track_width = (mode & 2) != 0 ? 0.5 : 0.0;
  opt.lateral_sign = (mode & 4) != 0 ? -1 : 1;
  opt.latch_faults = (mode & 8) == 0;
  intentnav::can::LoopbackBus bus(64);
  std::unique_ptr<intentnav::can::FrameTransport> host = bus.Connect();
  std::unique_ptr<intentnav::can::FrameTransport> base = bus.Connect();
  intentnav::can::AgilexBaseDriver driver(host.get(), opt);
  ag::ProtocolDetector detector;
  double now = 0.0;
  (void)driver.Enable(now);

  while (!in.empty()) {
    const CanFrame f = intentnav::fuzz::NextFrame(in, Ids());
    DecodeAll(f);
    detector.Observe(f);
    (void)detector.Check();
    // The driver only ever sees valid frames from a transport.
    if (intentnav::can::IsValid(f)) (void)base->Send(f);
    const uint8_t step = in.U8();
    now += (step & 0x0F) * 0.01;
    if ((step & 0x30) == 0x30) {
      intentnav::can::BodyTwist t{in.Double(0.5), in.Double(0.5), in.Double(1.0)};
      (void)driver.SendVelocity(t, now);
    }
    if ((step & 0xC0) == 0xC0) (void)driver.ClearFault(now);
    (void)driver.Poll(now);
    (void)driver.status();
    std::vector<CanFrame> sent;
    (void)base->Receive(&sent);  // drain what the driver sent
  }
  (void)driver.Disable(now);
  return 0;
}
