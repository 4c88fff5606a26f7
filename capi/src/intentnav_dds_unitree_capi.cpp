// The C API of the Unitree adapter (intentnav_dds.h): the Go2 sport / G1 loco client under
// the motion streamer and its watchdog, with the e-stop and fault latches of this layer.
#include "dds_capi_internal.h"

using namespace intentnav::dds_capi;

static_assert(static_cast<int>(dds::UnitreeRobot::kG1) == INTENTNAV_UNITREE_G1, "pinned");

/* ---------------------------------------------------------------- unitree ------------- */
struct intentnav_unitree : HandleBase {
  dds::Participant participant;
  dds::MotionStreamer streamer;
  dds::UnitreeOptions options;
  dds::RequestClient* client = nullptr;  // the request client inside the streamer's client
  dds::Go2SportClient* go2 = nullptr;
  dds::G1LocoClient* g1 = nullptr;
  bool estop = false;
  bool fault = false;
  int32_t fault_code = 0;
  std::string fault_text;
  double last_time = -1e300;
  double last_command = -1.0, last_trip = -1.0;
  uint64_t watchdog_seen = 0;
  double command_vx = 0.0, command_vy = 0.0, command_wz = 0.0;  // the caller's latest
};

namespace {

int32_t UnitreeCode(const std::string& message) {
  const std::string key = "unitree error ";
  const std::size_t at = message.find(key);
  if (at == std::string::npos) return 0;
  return static_cast<int32_t>(std::strtol(message.c_str() + at + key.size(), nullptr, 10));
}

Status BuildUnitree(const dds::DdsConfig& c, std::unique_ptr<intentnav_unitree>* out) {
  auto u = std::make_unique<intentnav_unitree>();
  u->options = c.unitree;
  INTENTNAV_RETURN_IF_ERROR(u->participant.Open(c.domain));
  dds::RequestClientOptions r;
  r.service = c.unitree.service;
  r.require_matched_reader = c.unitree.require_matched_reader;
  r.timeout_s = c.unitree.request_timeout;
  std::unique_ptr<dds::VelocityClient> client;
  if (c.unitree.robot == dds::UnitreeRobot::kG1) {
    auto g1 = std::make_unique<dds::G1LocoClient>();
    dds::G1LocoClientOptions g;
    g.request = r;
    g.default_duration_s = c.unitree.g1_velocity_duration;
    INTENTNAV_RETURN_IF_ERROR(g1->Open(u->participant, g));
    u->g1 = g1.get();
    u->client = &g1->client();
    client = std::move(g1);
  } else {
    auto go2 = std::make_unique<dds::Go2SportClient>();
    INTENTNAV_RETURN_IF_ERROR(go2->Open(u->participant, r));
    u->go2 = go2.get();
    u->client = &go2->client();
    client = std::move(go2);
  }
  INTENTNAV_RETURN_IF_ERROR(u->streamer.Init(std::move(client), c.unitree.streamer));
  *out = std::move(u);
  return Status::Ok();
}

Status UnitreeFromStruct(const intentnav_unitree_config& c, dds::DdsConfig* out) {
  INTENTNAV_RETURN_IF_ERROR(FromDomain(c.domain, &out->domain));
  if (c.robot != INTENTNAV_UNITREE_GO2 && c.robot != INTENTNAV_UNITREE_G1) {
    return Status(StatusCode::kInvalidArgument,
                  "config.robot " + std::to_string(c.robot) + " is not GO2 (0) or G1 (1)");
  }
  dds::UnitreeOptions& u = out->unitree;
  u.robot = static_cast<dds::UnitreeRobot>(c.robot);
  u.service = c.service != nullptr ? c.service : "sport";
  u.streamer.rate_hz = c.rate_hz;
  u.streamer.watchdog_s = c.watchdog_s;
  u.streamer.max_vx = c.max_vx;
  u.streamer.max_vy = c.max_vy;
  u.streamer.max_wz = c.max_wz;
  u.require_matched_reader = c.require_matched_reader != 0;
  u.request_timeout = c.request_timeout;
  u.g1_velocity_duration = c.g1_velocity_duration;
  return AsArgument(dds::ValidateDdsConfig(*out));
}

// A failed send latches the fault: zero is streamed (the streamer retries the stop every
// period) until intentnav_unitree_clear_fault.
void LatchFault(intentnav_unitree* u, const Status& s, double now) {
  if (!u->fault) {
    u->fault = true;
    u->fault_code = UnitreeCode(s.message());
    u->fault_text = intentnav::config::Printable(s.message(), 159);
    intentnav::Log(intentnav::LogLevel::kWarn, "unitree: fault latched: " + u->fault_text);
    (void)u->streamer.SetTarget(0.0, 0.0, 0.0, now);
  }
}

void NoteWatchdog(intentnav_unitree* u, double now) {
  const uint64_t trips = u->streamer.stats().watchdog_stops;
  if (trips != u->watchdog_seen) {
    u->watchdog_seen = trips;
    u->last_trip = now;
    intentnav::Log(intentnav::LogLevel::kWarn,
                   "unitree: no velocity command for " +
                       std::to_string(u->streamer.options().watchdog_s) + " s: robot stopped");
  }
}

Status UnitreeSetVelocity(intentnav_unitree* u, double vx, double vy, double wz, double now) {
  INTENTNAV_RETURN_IF_ERROR(CheckNow(now, u->last_time));
  if (!std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(wz))
    return Status(StatusCode::kNonFinite, "velocity is not finite");
  const bool latched = u->estop || u->fault;
  INTENTNAV_RETURN_IF_ERROR(latched ? u->streamer.SetTarget(0.0, 0.0, 0.0, now)
                                    : u->streamer.SetTarget(vx, vy, wz, now));
  u->last_time = now;
  u->last_command = now;
  u->command_vx = vx;
  u->command_vy = vy;
  u->command_wz = wz;
  return Status::Ok();
}

Status UnitreeTick(intentnav_unitree* u, double now) {
  INTENTNAV_RETURN_IF_ERROR(CheckNow(now, u->last_time));
  u->last_time = now;
  const Status s = u->streamer.Tick(now);
  NoteWatchdog(u, now);
  if (!s.ok()) {
    if (s.code() == StatusCode::kNonFinite || s.code() == StatusCode::kTimeBackwards) return s;
    LatchFault(u, s, now);
  }
  return Status::Ok();
}

Status UnitreeEstop(intentnav_unitree* u, int32_t engaged, double now) {
  INTENTNAV_RETURN_IF_ERROR(CheckNow(now, u->last_time));
  u->last_time = now;
  if (engaged == 0) {
    if (u->estop) intentnav::Log(intentnav::LogLevel::kInfo, "unitree: e-stop released");
    u->estop = false;
    return Status::Ok();
  }
  if (!u->estop) intentnav::Log(intentnav::LogLevel::kWarn, "unitree: e-stop engaged");
  u->estop = true;
  const Status s = u->streamer.Stop(now);  // retried by tick until it goes out
  if (!s.ok()) LatchFault(u, s, now);
  return Status::Ok();
}

Status UnitreeCall(intentnav_unitree* u, int32_t command, int32_t argument) {
  if (u->go2 != nullptr) {
    switch (command) {
      case INTENTNAV_UNITREE_CMD_STOP_MOVE:
        return u->go2->StopMove();
      case INTENTNAV_UNITREE_CMD_BALANCE_STAND:
        return u->go2->BalanceStand();
      case INTENTNAV_UNITREE_CMD_STAND_UP:
        return u->go2->StandUp();
      case INTENTNAV_UNITREE_CMD_STAND_DOWN:
        return u->go2->StandDown();
      case INTENTNAV_UNITREE_CMD_RECOVERY_STAND:
        return u->go2->RecoveryStand();
      case INTENTNAV_UNITREE_CMD_DAMP:
        return u->go2->Damp();
      default:
        break;
    }
  } else if (u->g1 != nullptr) {
    if (command == INTENTNAV_UNITREE_CMD_SET_FSM_ID) return u->g1->SetFsmId(argument);
    if (command == INTENTNAV_UNITREE_CMD_STOP_MOVE) return u->g1->StopMove();
  }
  return Status(StatusCode::kInvalidArgument,
                "command " + std::to_string(command) + " is not a command of the " +
                    (u->g1 != nullptr ? "G1 (STOP_MOVE, SET_FSM_ID)" : "Go2 (STOP_MOVE .. DAMP)"));
}

void FillUnitreeStatus(const intentnav_unitree& u, intentnav_unitree_status* r) {
  const dds::MotionStreamerStats& st = u.streamer.stats();
  r->robot_readers = u.client->matched_readers();
  if (u.fault) {
    r->state = INTENTNAV_UNITREE_FAULT;
  } else if (u.estop) {
    r->state = INTENTNAV_UNITREE_ESTOP;
  } else {
    r->state = r->robot_readers > 0 ? INTENTNAV_UNITREE_READY : INTENTNAV_UNITREE_NO_ROBOT;
  }
  if (u.estop) {
    r->stop = INTENTNAV_UNITREE_STOP_ESTOP;
  } else if (u.fault) {
    r->stop = INTENTNAV_UNITREE_STOP_FAULT;
  } else if (u.streamer.streaming()) {
    r->stop = INTENTNAV_UNITREE_STOP_NONE;
  } else if (u.last_trip >= 0.0 && u.last_trip >= u.last_command) {
    r->stop = INTENTNAV_UNITREE_STOP_COMMAND_STALE;
  } else {
    r->stop = INTENTNAV_UNITREE_STOP_IDLE;
  }
  r->fault_code = u.fault ? u.fault_code : 0;
  CopyText(r->fault, sizeof r->fault, u.fault ? u.fault_text : std::string());
  r->commanded_vx = u.streamer.target_vx();
  r->commanded_vy = u.streamer.target_vy();
  r->commanded_wz = u.streamer.target_wz();
  r->velocity_sent = st.velocity_sent;
  r->stops_sent = st.stops_sent;
  r->send_errors = st.send_errors;
  r->watchdog_trips = st.watchdog_stops;
  r->last_command_time = u.last_command;
  r->last_stop_time = st.last_stop_sent_time;
  r->last_trip_time = u.last_trip;
}

}  // namespace

extern "C" {

/* ---- unitree */
void intentnav_unitree_config_init(intentnav_unitree_config* c) {
  if (c == nullptr) return;
  std::memset(c, 0, sizeof *c);
  c->struct_size = sizeof *c;
  InitDomain(&c->domain);
  const dds::UnitreeOptions d;
  c->robot = INTENTNAV_UNITREE_GO2;
  c->service = "sport";
  c->rate_hz = d.streamer.rate_hz;
  c->watchdog_s = d.streamer.watchdog_s;
  c->max_vx = d.streamer.max_vx;
  c->max_vy = d.streamer.max_vy;
  c->max_wz = d.streamer.max_wz;
  c->require_matched_reader = d.require_matched_reader ? 1 : 0;
  c->request_timeout = d.request_timeout;
  c->g1_velocity_duration = d.g1_velocity_duration;
}

intentnav_status intentnav_unitree_create(const intentnav_unitree_config* config,
                                          uint32_t api_version, intentnav_unitree** out) {
  return CreateHandle(
      api_version, out,
      [&](dds::DdsConfig* c) {
        if (config == nullptr) return Status(StatusCode::kNullArgument, "config is NULL");
        INTENTNAV_RETURN_IF_ERROR(CheckStructSize(
            config, offsetof(intentnav_unitree_config, g1_velocity_duration) + sizeof(double),
            "intentnav_unitree_config"));
        return UnitreeFromStruct(*config, c);
      },
      BuildUnitree);
}

intentnav_status intentnav_unitree_create_from_yaml(const char* yaml_text, uint32_t api_version,
                                                    intentnav_unitree** out) {
  return CreateHandle(
      api_version, out, [&](dds::DdsConfig* c) { return ConfigFromYaml(yaml_text, c); },
      BuildUnitree);
}

intentnav_status intentnav_unitree_create_from_file(const char* path, uint32_t api_version,
                                                    intentnav_unitree** out) {
  return CreateHandle(
      api_version, out, [&](dds::DdsConfig* c) { return ConfigFromFile(path, c); }, BuildUnitree);
}

void intentnav_unitree_destroy(intentnav_unitree* u) {
  try {
    if (u == nullptr) return;
    {
      std::lock_guard<std::mutex> lock(u->mutex);
      // A walking robot must not be left walking by a closed handle.
      if (u->streamer.streaming()) (void)u->streamer.Stop(std::max(u->last_time, 0.0));
    }
    delete u;
  } catch (...) {
    // Destructors do not throw; the firewall stays anyway.
  }
}

const char* intentnav_unitree_last_error(const intentnav_unitree* u) { return LastError(u); }

intentnav_status intentnav_unitree_wait_for_robot(intentnav_unitree* u, double timeout_s) {
  return Guarded(u, "unitree", [&] {
    if (!std::isfinite(timeout_s)) return Status(StatusCode::kNonFinite, "timeout_s is not finite");
    if (timeout_s < 0.0) return Status(StatusCode::kInvalidArgument, "timeout_s is negative");
    // Both directions: the robot reads requests, and its replies reach this client.
    const auto t0 = std::chrono::steady_clock::now();
    INTENTNAV_RETURN_IF_ERROR(u->client->WaitForMatchedReader(timeout_s));
    while (u->client->matched_responders() == 0) {
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >
          timeout_s) {
        return Status(StatusCode::kTimeout, "the robot reads requests but its response topic (" +
                                                dds::unitree::ResponseTopic(u->options.service) +
                                                ") has no publisher");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return Status::Ok();
  });
}

intentnav_status intentnav_unitree_set_velocity(intentnav_unitree* u, double vx, double vy,
                                                double wz, double now) {
  return Guarded(u, "unitree", [&] { return UnitreeSetVelocity(u, vx, vy, wz, now); });
}

intentnav_status intentnav_unitree_tick(intentnav_unitree* u, double now) {
  return Guarded(u, "unitree", [&] { return UnitreeTick(u, now); });
}

intentnav_status intentnav_unitree_estop(intentnav_unitree* u, int32_t engaged, double now) {
  return Guarded(u, "unitree", [&] { return UnitreeEstop(u, engaged, now); });
}

intentnav_status intentnav_unitree_clear_fault(intentnav_unitree* u, double now) {
  return Guarded(u, "unitree", [&] {
    INTENTNAV_RETURN_IF_ERROR(CheckNow(now, u->last_time));
    u->last_time = now;
    if (u->fault) intentnav::Log(intentnav::LogLevel::kInfo, "unitree: fault cleared");
    u->fault = false;
    u->fault_code = 0;
    u->fault_text.clear();
    return Status::Ok();
  });
}

intentnav_status intentnav_unitree_call(intentnav_unitree* u, int32_t command, int32_t argument) {
  return Guarded(u, "unitree", [&] { return UnitreeCall(u, command, argument); });
}

intentnav_status intentnav_unitree_get_status(const intentnav_unitree* u,
                                              intentnav_unitree_status* out) {
  return Guarded(u, "unitree", [&] {
    if (out == nullptr) return Status(StatusCode::kNullArgument, "status is NULL");
    INTENTNAV_RETURN_IF_ERROR(
        CheckStructSize(out, offsetof(intentnav_unitree_status, last_trip_time) + sizeof(double),
                        "intentnav_unitree_status"));
    intentnav_unitree_status r;
    std::memset(&r, 0, sizeof r);
    FillUnitreeStatus(*u, &r);
    CopyOut(out, r);
    return Status::Ok();
  });
}

}  // extern "C"
