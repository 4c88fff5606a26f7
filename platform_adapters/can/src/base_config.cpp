#include "intentnav/can/base_config.h"

#include <algorithm>
#include <cstdlib>

#include "intentnav/can/slcan_transport.h"
#include "intentnav/can/socketcan_transport.h"
#include "intentnav/config/config_file.h"
#include "intentnav/config/yaml_section.h"

namespace intentnav::can {
namespace {

using config::Section;

Status ParseAgilex(Section& parent, AgilexDriverOptions* o) {
  Section s = parent.Sub("agilex");
  INTENTNAV_RETURN_IF_ERROR(s.Check());
  INTENTNAV_RETURN_IF_ERROR(s.Get("enable_retry_period", &o->enable_retry_period));
  INTENTNAV_RETURN_IF_ERROR(s.Get("omni", &o->omni));
  INTENTNAV_RETURN_IF_ERROR(s.Get("lateral_sign", &o->lateral_sign));
  INTENTNAV_RETURN_IF_ERROR(s.Get("odometry_track_width", &o->odometry_track_width));
  INTENTNAV_RETURN_IF_ERROR(s.Get("fault_mask", &o->fault_mask));
  INTENTNAV_RETURN_IF_ERROR(s.Get("latch_faults", &o->latch_faults));
  INTENTNAV_RETURN_IF_ERROR(s.Get("odometry_max_wheel_speed", &o->odometry_max_wheel_speed));
  return s.Finish();
}

Status GetSigns(Section& s, const char* key, std::array<int, 4>* signs) {
  std::vector<std::string> v;
  INTENTNAV_RETURN_IF_ERROR(s.GetStrings(key, &v));
  if (v.empty()) return Status::Ok();
  if (v.size() != 4)
    return Status(StatusCode::kConfigInvalidValue,
                  std::string("base.cia402.") + key + ": expected 4 signs (FL, FR, RL, RR)");
  for (std::size_t i = 0; i < 4; ++i) {
    if (v[i] != "1" && v[i] != "-1" && v[i] != "+1")
      return Status(StatusCode::kConfigInvalidValue,
                    std::string("base.cia402.") + key + ": '" + v[i] + "' is not +1 or -1");
    (*signs)[i] = v[i] == "-1" ? -1 : 1;
  }
  return Status::Ok();
}

// 0x6083/0x6084 sub-indices: ZLAC has one per channel ([1, 2]), others a single object ([0]).
Status GetRampSubindices(Section& s, std::vector<uint8_t>* out) {
  std::vector<std::string> v;
  INTENTNAV_RETURN_IF_ERROR(s.GetStrings("ramp_subindices", &v));
  if (v.empty()) return Status::Ok();
  std::vector<uint8_t> parsed;
  for (const std::string& e : v) {
    char* end = nullptr;
    const long n = std::strtol(e.c_str(), &end, 10);
    if (end == e.c_str() || *end != '\0' || n < 0 || n > 255)
      return Status(StatusCode::kConfigInvalidValue,
                    "base.cia402.ramp_subindices: '" + e + "' is not a sub-index in [0, 255]");
    parsed.push_back(static_cast<uint8_t>(n));
  }
  *out = std::move(parsed);
  return Status::Ok();
}

Status ParseCia402(Section& parent, Cia402MecanumOptions* o) {
  Section s = parent.Sub("cia402");
  INTENTNAV_RETURN_IF_ERROR(s.Check());
  int front = o->front_node, rear = o->rear_node, fl = o->front_left_channel,
      fr = o->front_right_channel, rl = o->rear_left_channel, rr = o->rear_right_channel;
  INTENTNAV_RETURN_IF_ERROR(s.Get("front_node", &front));
  INTENTNAV_RETURN_IF_ERROR(s.Get("rear_node", &rear));
  INTENTNAV_RETURN_IF_ERROR(s.Get("front_left_channel", &fl));
  INTENTNAV_RETURN_IF_ERROR(s.Get("front_right_channel", &fr));
  INTENTNAV_RETURN_IF_ERROR(s.Get("rear_left_channel", &rl));
  INTENTNAV_RETURN_IF_ERROR(s.Get("rear_right_channel", &rr));
  for (int v : {front, rear}) {
    if (v < 1 || v > 127)
      return Status(StatusCode::kConfigInvalidValue, "base.cia402: node ids must be in [1, 127]");
  }
  for (int v : {fl, fr, rl, rr}) {
    if (v != 1 && v != 2)
      return Status(StatusCode::kConfigInvalidValue, "base.cia402: channels must be 1 or 2");
  }
  o->front_node = static_cast<uint8_t>(front);
  o->rear_node = static_cast<uint8_t>(rear);
  o->front_left_channel = static_cast<uint8_t>(fl);
  o->front_right_channel = static_cast<uint8_t>(fr);
  o->rear_left_channel = static_cast<uint8_t>(rl);
  o->rear_right_channel = static_cast<uint8_t>(rr);
  INTENTNAV_RETURN_IF_ERROR(s.Get("half_wheelbase", &o->kinematics.lx));
  INTENTNAV_RETURN_IF_ERROR(s.Get("half_track", &o->kinematics.ly));
  INTENTNAV_RETURN_IF_ERROR(s.Get("wheel_radius", &o->kinematics.wheel_radius));
  INTENTNAV_RETURN_IF_ERROR(GetSigns(s, "wheel_signs", &o->kinematics.signs));
  INTENTNAV_RETURN_IF_ERROR(s.Get("gear_ratio", &o->gear_ratio));
  INTENTNAV_RETURN_IF_ERROR(s.Get("max_rpm", &o->max_rpm));
  INTENTNAV_RETURN_IF_ERROR(GetRampSubindices(s, &o->ramp_subindices));
  INTENTNAV_RETURN_IF_ERROR(s.Get("acceleration_ms", &o->acceleration_ms));
  INTENTNAV_RETURN_IF_ERROR(s.Get("deceleration_ms", &o->deceleration_ms));
  INTENTNAV_RETURN_IF_ERROR(s.Get("heartbeat_period_ms", &o->heartbeat_period_ms));
  INTENTNAV_RETURN_IF_ERROR(s.Get("heartbeat_timeout", &o->heartbeat_timeout));
  INTENTNAV_RETURN_IF_ERROR(s.Get("comm_loss_ms", &o->comm_loss_ms));
  std::string path = o->velocity_path == Cia402VelocityPath::kSdo ? "sdo" : "rpdo";
  INTENTNAV_RETURN_IF_ERROR(s.Get("velocity_path", &path));
  if (path != "rpdo" && path != "sdo")
    return Status(StatusCode::kConfigInvalidValue,
                  "base.cia402.velocity_path: '" + path + "' is not rpdo or sdo");
  o->velocity_path = path == "sdo" ? Cia402VelocityPath::kSdo : Cia402VelocityPath::kRpdo;
  INTENTNAV_RETURN_IF_ERROR(s.Get("configure_pdo_mapping", &o->configure_pdo_mapping));
  INTENTNAV_RETURN_IF_ERROR(s.Get("tpdo_period_ms", &o->tpdo_period_ms));
  INTENTNAV_RETURN_IF_ERROR(s.Get("feedback_timeout", &o->feedback_timeout));
  INTENTNAV_RETURN_IF_ERROR(s.Get("feedback_rpm_per_unit", &o->feedback_rpm_per_unit));
  INTENTNAV_RETURN_IF_ERROR(s.Get("sdo_timeout", &o->sdo.timeout));
  INTENTNAV_RETURN_IF_ERROR(s.Get("sdo_retries", &o->sdo.retries));
  INTENTNAV_RETURN_IF_ERROR(s.Get("state_timeout", &o->state_timeout));
  INTENTNAV_RETURN_IF_ERROR(s.Get("status_poll_period", &o->status_poll_period));
  INTENTNAV_RETURN_IF_ERROR(s.Get("auto_reenable", &o->auto_reenable));
  return s.Finish();
}

Status Parse(const YAML::Node& root, BaseConfig* c) {
  Section top(root, "");
  INTENTNAV_RETURN_IF_ERROR(top.Check());
  Section b = top.Sub("base");
  INTENTNAV_RETURN_IF_ERROR(b.Check());
  INTENTNAV_RETURN_IF_ERROR(b.Get("protocol", &c->protocol));
  if (c->protocol != "agilex" && c->protocol != "cia402")
    return Status(StatusCode::kConfigInvalidValue,
                  "base.protocol: '" + c->protocol + "' is not agilex or cia402");
  INTENTNAV_RETURN_IF_ERROR(b.Get("transport", &c->transport));
  INTENTNAV_RETURN_IF_ERROR(b.Get("slcan_bitrate", &c->slcan_bitrate));
  Section l = b.Sub("limits");
  INTENTNAV_RETURN_IF_ERROR(l.Check());
  VelocityLimits& lim = c->controller.limits;
  INTENTNAV_RETURN_IF_ERROR(l.Get("max_vx", &lim.max_vx));
  INTENTNAV_RETURN_IF_ERROR(l.Get("max_vy", &lim.max_vy));
  INTENTNAV_RETURN_IF_ERROR(l.Get("max_wz", &lim.max_wz));
  INTENTNAV_RETURN_IF_ERROR(l.Get("max_ax", &lim.max_ax));
  INTENTNAV_RETURN_IF_ERROR(l.Get("max_ay", &lim.max_ay));
  INTENTNAV_RETURN_IF_ERROR(l.Get("max_aw", &lim.max_aw));
  INTENTNAV_RETURN_IF_ERROR(l.Finish());
  INTENTNAV_RETURN_IF_ERROR(b.Get("command_rate", &c->controller.command_rate));
  Section w = b.Sub("watchdog");
  INTENTNAV_RETURN_IF_ERROR(w.Check());
  INTENTNAV_RETURN_IF_ERROR(w.Get("command_timeout", &c->controller.command_timeout));
  INTENTNAV_RETURN_IF_ERROR(w.Get("pose_timeout", &c->controller.pose_timeout));
  INTENTNAV_RETURN_IF_ERROR(w.Get("feedback_timeout", &c->controller.feedback_timeout));
  INTENTNAV_RETURN_IF_ERROR(w.Finish());
  // Unless given, the fastest plausible wheel speed is twice what the limits allow (a
  // wheel on the outside of a turn at full speed), so a counter step beyond it is a reset.
  c->agilex.odometry_max_wheel_speed = -1.0;
  INTENTNAV_RETURN_IF_ERROR(ParseAgilex(b, &c->agilex));
  if (c->agilex.odometry_max_wheel_speed == -1.0) {
    const double half_track = 0.5 * c->agilex.odometry_track_width;
    c->agilex.odometry_max_wheel_speed =
        std::max(0.5, 2.0 * (lim.max_vx + lim.max_wz * half_track));
  }
  INTENTNAV_RETURN_IF_ERROR(ParseCia402(b, &c->cia402));
  INTENTNAV_RETURN_IF_ERROR(b.Finish());
  return top.Finish();
}

// Range checks the drivers and the controller already own, with the config's key names.
Status Validate(const BaseConfig& c) {
  Status s = BaseController::ValidateOptions(c.controller);
  if (!s.ok()) return Status(StatusCode::kConfigInvalidValue, "base: " + s.message());
  s = AgilexBaseDriver::ValidateOptions(c.agilex);
  if (!s.ok()) return Status(StatusCode::kConfigInvalidValue, "base.agilex: " + s.message());
  s = Cia402MecanumDriver(nullptr, c.cia402).ValidateOptions();
  if (!s.ok()) return Status(StatusCode::kConfigInvalidValue, "base.cia402: " + s.message());
  return Status::Ok();
}

}  // namespace

Status ParseBaseConfig(const std::string& yaml_text, BaseConfig* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "base config output is NULL");
  YAML::Node root;
  INTENTNAV_RETURN_IF_ERROR(config::LoadSingleDocument(yaml_text, &root));
  BaseConfig parsed = *out;
  INTENTNAV_RETURN_IF_ERROR(Parse(root, &parsed));
  INTENTNAV_RETURN_IF_ERROR(Validate(parsed));
  *out = parsed;
  return Status::Ok();
}

Status LoadBaseConfigFile(const std::string& path, BaseConfig* out) {
  // The same reader as the navigator's files: a regular file of at most 1 MiB, or refused.
  std::string text;
  INTENTNAV_RETURN_IF_ERROR(config::ReadConfigFile(path, &text));
  return ParseBaseConfig(text, out);
}

Status OpenCanTransport(const std::string& spec, uint32_t slcan_bitrate,
                        std::unique_ptr<FrameTransport>* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "transport output is NULL");
  if (spec.rfind("socketcan:", 0) == 0 && spec.size() > 10) {
    auto t = std::make_unique<SocketCanTransport>();
    INTENTNAV_RETURN_IF_ERROR(t->Open(spec.substr(10)));
    *out = std::move(t);
    return Status::Ok();
  }
  if (spec.rfind("slcan:", 0) == 0 && spec.size() > 6) {
    auto t = std::make_unique<SlcanTransport>();
    INTENTNAV_RETURN_IF_ERROR(t->Open(spec.substr(6), slcan_bitrate));
    *out = std::move(t);
    return Status::Ok();
  }
  return Status(StatusCode::kInvalidArgument,
                "transport '" + spec + "' is not socketcan:<interface> or slcan:<device>");
}

Status ProtocolBaseConfig(int32_t protocol, bool omni, BaseConfig* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "base config output is NULL");
  BaseConfig b;
  if (protocol == 0) {
    b.protocol = "agilex";
    b.agilex.omni = omni;
    b.agilex.odometry_track_width = 0.5;
  } else if (protocol == 1) {
    b.protocol = "cia402";
    b.cia402.kinematics.signs = {1, -1, 1, -1};  // right-side motors mirror-mounted
  } else {
    return Status(StatusCode::kInvalidArgument, "config.protocol " + std::to_string(protocol) +
                                                    " is not AGILEX (0) or CIA402_MECANUM (1)");
  }
  *out = std::move(b);
  return Status::Ok();
}

Status CreateBaseDriver(const BaseConfig& config, FrameTransport* transport,
                        std::unique_ptr<BaseDriver>* out) {
  if (transport == nullptr || out == nullptr)
    return Status(StatusCode::kNullArgument, "transport and driver output must not be NULL");
  INTENTNAV_RETURN_IF_ERROR(Validate(config));
  if (config.protocol == "agilex") {
    *out = std::make_unique<AgilexBaseDriver>(transport, config.agilex);
  } else if (config.protocol == "cia402") {
    *out = std::make_unique<Cia402MecanumDriver>(transport, config.cia402);
  } else {
    return Status(StatusCode::kInvalidArgument,
                  "protocol '" + config.protocol + "' is not agilex or cia402");
  }
  return Status::Ok();
}

}  // namespace intentnav::can
