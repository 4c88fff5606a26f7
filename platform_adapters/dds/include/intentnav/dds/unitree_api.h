// Unitree SDK2 request/response conventions: topic names per service, api ids of the Go2
// sport and G1 loco services, and the robot's error codes.
#pragma once

#include <cstdint>
#include <string>

#include "intentnav/core/status.h"

namespace intentnav::dds::unitree {

// Go2 sport service ("sport").
constexpr int64_t kGo2Damp = 1001;
constexpr int64_t kGo2BalanceStand = 1002;
constexpr int64_t kGo2StopMove = 1003;
constexpr int64_t kGo2StandUp = 1004;
constexpr int64_t kGo2StandDown = 1005;
constexpr int64_t kGo2RecoveryStand = 1006;
constexpr int64_t kGo2Move = 1008;
// G1 loco service ("sport" on current firmware, "loco" on older).
constexpr int64_t kG1SetFsmId = 7101;
constexpr int64_t kG1SetVelocity = 7105;

// Error codes in Response_.header.status.code (0 = success).
constexpr int32_t kErrNoMatchedReader = 3102;  // SDK: RPC_ERR_CLIENT_SEND, no matched reader
constexpr int32_t kErrTimeout = 3104;          // SDK: RPC_ERR_CLIENT_API_TIMEOUT
// Server-side rejections (unitree_sdk2 rpc: RPC_ERR_SERVER_API_NOT_IMPL / _API_PARAMETER).
constexpr int32_t kErrApiNotImplemented = 3203;
constexpr int32_t kErrBadParameter = 3204;

// Service names are single topic segments: [A-Za-z0-9_]+. Otherwise kInvalidArgument.
Status ValidateServiceName(const std::string& service);
std::string RequestTopic(const std::string& service);   // "rt/api/<service>/request"
std::string ResponseTopic(const std::string& service);  // "rt/api/<service>/response"

// 0 → Ok; 3102 → kNotReady, 3104 → kTimeout, 3204 → kInvalidArgument, others → kIo. The
// message always carries the numeric code and `context`.
Status CodeToStatus(int32_t code, const std::string& context);

}  // namespace intentnav::dds::unitree
