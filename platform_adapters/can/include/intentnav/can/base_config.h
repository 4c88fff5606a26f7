// Typed options of a CAN wheeled base, loaded from YAML (strict: unknown keys and bad values
// are errors naming the key), plus the factories the samples and the C API share: open the
// transport a config names and build the protocol driver it asks for.
//
//   base:
//     protocol: agilex            # agilex | cia402
//     transport: socketcan:can0   # socketcan:<if> | slcan:<device>
//     slcan_bitrate: 500000
//     limits: {max_vx: 0.5, max_vy: 0.0, max_wz: 1.0, max_ax: 1.0, max_ay: 1.0, max_aw: 2.0}
//     command_rate: 50
//     watchdog: {command_timeout: 0.3, pose_timeout: 0.3, feedback_timeout: 0.3}
//     agilex: {omni: false, lateral_sign: 1, odometry_track_width: 0.5}
//     cia402: {front_node: 1, rear_node: 2, ...}
#pragma once

#include <memory>
#include <string>

#include "intentnav/can/agilex_base_driver.h"
#include "intentnav/can/base_controller.h"
#include "intentnav/can/cia402_mecanum_driver.h"
#include "intentnav/can/frame_transport.h"

namespace intentnav::can {

struct BaseConfig {
  std::string protocol = "agilex";  // agilex | cia402
  std::string transport = "socketcan:can0";
  uint32_t slcan_bitrate = 500000;
  BaseControllerOptions controller;
  AgilexDriverOptions agilex;
  Cia402MecanumOptions cia402;
};

Status ParseBaseConfig(const std::string& yaml_text, BaseConfig* out);
Status LoadBaseConfigFile(const std::string& path, BaseConfig* out);

// "socketcan:<interface>" or "slcan:<device>" (bitrate for slcan).
Status OpenCanTransport(const std::string& spec, uint32_t slcan_bitrate,
                        std::unique_ptr<FrameTransport>* out);

// The protocol part of a base described by the C API's intentnav_base_config (protocol 0
// AgileX, 1 CiA 402 mecanum; omni: the base drives sideways, max_vy > 0), with the drivers'
// own defaults for everything that struct does not carry. Shared by the base controller's C
// API and the simulator's C API, so a simulated base answers like the driver expects.
Status ProtocolBaseConfig(int32_t protocol, bool omni, BaseConfig* out);

// The driver of config.protocol on `transport` (not owned).
Status CreateBaseDriver(const BaseConfig& config, FrameTransport* transport,
                        std::unique_ptr<BaseDriver>* out);

}  // namespace intentnav::can
