// The simulated CAN base of the simulator's C API: a SimulatedCanBase on an in-process bus,
// whose host end is handed out as an intentnav_can_transport plug-in, so the shipped
// libintentnav drives it through the same code path as a vendor's own CAN stack.
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "intentnav/can/base_config.h"
#include "intentnav/can/loopback_transport.h"
#include "intentnav/sim/can/simulated_can_base.h"
#include "sim_capi_internal.h"

using intentnav::Status;
using intentnav::StatusCode;
namespace can = intentnav::can;
namespace simcapi = intentnav::sim::capi;

static_assert(static_cast<int>(can::SimCondition::kPowerCycle) == INTENTNAV_SIM_CAN_POWER_CYCLE,
              "pinned");
static_assert(static_cast<int>(can::SimCondition::kFault) == INTENTNAV_SIM_CAN_FAULT, "pinned");
static_assert(static_cast<int>(can::BusState::kClosed) == 4, "pinned");

struct intentnav_sim_can_base {
  can::LoopbackBus bus;
  std::unique_ptr<can::FrameTransport> host, peer;
  std::unique_ptr<can::SimulatedCanBase> sim;
  std::vector<can::CanFrame> received;  // scratch of the host's receive
  bool silent = false;
  double clock = -1.0;
};

namespace {

intentnav_status ToC(const Status& s) {
  return s.ok() ? INTENTNAV_OK : static_cast<intentnav_status>(static_cast<int>(s.code()));
}

intentnav_status Send(void* user, const intentnav_can_frame* c) {
  try {
    if (user == nullptr || c == nullptr) return INTENTNAV_ERROR_NULL_ARGUMENT;
    can::CanFrame f;
    f.id = c->id;
    f.extended = c->extended != 0;
    f.remote = c->remote != 0;
    f.dlc = c->dlc;
    std::memcpy(f.data.data(), c->data, sizeof c->data);
    return ToC(static_cast<intentnav_sim_can_base*>(user)->host->Send(f));
  } catch (...) {
    return INTENTNAV_ERROR_INTERNAL;
  }
}

intentnav_status Receive(void* user, intentnav_can_frame* frames, size_t capacity, size_t* count) {
  try {
    if (user == nullptr || count == nullptr || (frames == nullptr && capacity > 0))
      return INTENTNAV_ERROR_NULL_ARGUMENT;
    auto* b = static_cast<intentnav_sim_can_base*>(user);
    b->received.clear();
    const Status s = b->host->Receive(&b->received, capacity);
    *count = 0;
    if (!s.ok()) return ToC(s);
    for (const can::CanFrame& f : b->received) {
      intentnav_can_frame& c = frames[(*count)++];
      c.id = f.id;
      c.extended = f.extended ? 1 : 0;
      c.remote = f.remote ? 1 : 0;
      c.dlc = f.dlc;
      std::memcpy(c.data, f.data.data(), sizeof c.data);
    }
    return INTENTNAV_OK;
  } catch (...) {
    return INTENTNAV_ERROR_INTERNAL;
  }
}

// Advances the simulated base to `now` (it answers the host's frames of the last tick).
intentnav_status Poll(void* user, double now) {
  try {
    if (user == nullptr) return INTENTNAV_ERROR_NULL_ARGUMENT;
    auto* b = static_cast<intentnav_sim_can_base*>(user);
    if (!std::isfinite(now)) return INTENTNAV_ERROR_NON_FINITE;
    if (b->clock >= 0.0 && now < b->clock) return INTENTNAV_ERROR_TIME_BACKWARDS;
    const double dt = b->clock < 0.0 ? 0.0 : now - b->clock;
    b->clock = now;
    return b->silent ? INTENTNAV_OK : ToC(b->sim->Step(now, dt));
  } catch (...) {
    return INTENTNAV_ERROR_INTERNAL;
  }
}

int32_t BusStateOf(void* user) {
  if (user == nullptr) return static_cast<int32_t>(can::BusState::kClosed);
  return static_cast<int32_t>(static_cast<intentnav_sim_can_base*>(user)->host->Health().state);
}

Status Create(uint32_t api_version, const can::BaseConfig& config, intentnav_sim_can_base** out) {
  INTENTNAV_RETURN_IF_ERROR(simcapi::CheckVersion(api_version));
  auto b = std::make_unique<intentnav_sim_can_base>();
  b->host = b->bus.Connect();
  b->peer = b->bus.Connect();
  INTENTNAV_RETURN_IF_ERROR(can::SimulatedCanBase::Create(config, b->peer.get(), &b->sim));
  *out = b.release();
  return Status::Ok();
}

}  // namespace

extern "C" {

intentnav_status intentnav_sim_can_base_create(const intentnav_base_config* config,
                                               uint32_t api_version, intentnav_sim_can_base** out) {
  return simcapi::Guarded([&] {
    if (config == nullptr || out == nullptr)
      return Status(StatusCode::kNullArgument, "config or out is NULL");
    *out = nullptr;
    INTENTNAV_RETURN_IF_ERROR(simcapi::CheckStructSize(
        config, offsetof(intentnav_base_config, feedback_timeout) + sizeof(double),
        "intentnav_base_config"));
    can::BaseConfig bc;
    INTENTNAV_RETURN_IF_ERROR(can::ProtocolBaseConfig(config->protocol, config->max_vy > 0.0, &bc));
    return Create(api_version, bc, out);
  });
}

intentnav_status intentnav_sim_can_base_create_from_file(const char* path, uint32_t api_version,
                                                         intentnav_sim_can_base** out) {
  return simcapi::Guarded([&] {
    if (path == nullptr || out == nullptr)
      return Status(StatusCode::kNullArgument, "path or out is NULL");
    *out = nullptr;
    INTENTNAV_RETURN_IF_ERROR(simcapi::CheckVersion(api_version));
    can::BaseConfig bc;
    INTENTNAV_RETURN_IF_ERROR(can::LoadBaseConfigFile(path, &bc));
    return Create(api_version, bc, out);
  });
}

void intentnav_sim_can_base_destroy(intentnav_sim_can_base* sim) {
  try {
    delete sim;
  } catch (...) {
    // Destructors do not throw; the firewall stays anyway.
  }
}

intentnav_status intentnav_sim_can_base_transport(intentnav_sim_can_base* sim,
                                                  intentnav_can_transport* transport) {
  return simcapi::Guarded([&] {
    if (sim == nullptr || transport == nullptr)
      return Status(StatusCode::kNullArgument, "sim or transport is NULL");
    std::memset(transport, 0, sizeof *transport);
    transport->struct_size = sizeof *transport;
    transport->user = sim;
    transport->send = Send;
    transport->receive = Receive;
    transport->poll = Poll;
    transport->bus_state = BusStateOf;
    return Status::Ok();
  });
}

intentnav_status intentnav_sim_can_base_set(intentnav_sim_can_base* sim, int32_t condition,
                                            int32_t active) {
  return simcapi::Guarded([&] {
    if (sim == nullptr) return Status(StatusCode::kNullArgument, "sim is NULL");
    switch (condition) {
      case INTENTNAV_SIM_CAN_SILENT:
        sim->silent = active != 0;
        return Status::Ok();
      case INTENTNAV_SIM_CAN_RC_OVERRIDE:
      case INTENTNAV_SIM_CAN_ESTOP:
      case INTENTNAV_SIM_CAN_FAULT:
      case INTENTNAV_SIM_CAN_POWER_CYCLE:
        return sim->sim->Set(static_cast<can::SimCondition>(condition), active != 0);
      default:
        return Status(StatusCode::kInvalidArgument, "sim condition " + std::to_string(condition) +
                                                        " is not RC_OVERRIDE..POWER_CYCLE (1..5)");
    }
  });
}

intentnav_status intentnav_sim_can_base_velocity(const intentnav_sim_can_base* sim, double* vx,
                                                 double* vy, double* wz) {
  return simcapi::Guarded([&] {
    if (sim == nullptr || vx == nullptr || vy == nullptr || wz == nullptr)
      return Status(StatusCode::kNullArgument, "sim, vx, vy or wz is NULL");
    const can::BodyTwist v = sim->sim->velocity();
    *vx = v.vx;
    *vy = v.vy;
    *wz = v.wz;
    return Status::Ok();
  });
}

}  // extern "C"
