// RequestClient: Unitree SDK2's request/response RPC for one service, over
// rt/api/<service>/request and rt/api/<service>/response. Each request gets the next
// identity.id (monotonically increasing); a reply is matched on identity.id.
// Nothing blocks except WaitResponse()/Call(), which poll until their timeout.
// Not thread-safe: use one instance from one thread.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/dds/entity.h"
#include "intentnav/dds/participant.h"

namespace intentnav::dds {

struct RequestClientOptions {
  std::string service = "sport";
  int64_t lease_id = 0;
  int32_t priority = 0;
  int64_t first_id = 1;  // identity.id of the first request
  // Refuse to send (as the robot's error 3102) while no reader matches the request topic,
  // i.e. no robot is there. Off: write anyway (DDS drops it).
  bool require_matched_reader = true;
  double timeout_s = 1.0;                  // Call() default
  uint32_t response_depth = 32;            // replies buffered in the reader
  std::size_t max_pending_responses = 64;  // replies kept for later TryTakeResponse()
};

struct UnitreeResponse {
  int64_t id = 0;
  int64_t api_id = 0;
  int32_t code = 0;
  std::string data;
  std::vector<uint8_t> binary;
};

class RequestClient {
 public:
  Status Open(const Participant& participant, const RequestClientOptions& options = {});

  // Writes one Request_. `id` (optional) receives its identity.id. With
  // require_matched_reader and no reader: kNotReady, message "unitree error 3102 ...".
  Status Send(int64_t api_id, const std::string& parameter, bool noreply, int64_t* id = nullptr,
              const std::vector<uint8_t>& binary = {});

  // The reply to request `id`, if it has arrived: kNotReady when not yet; a non-zero
  // status code becomes the matching Status (CodeToStatus), with *out still filled.
  Status TryTakeResponse(int64_t id, UnitreeResponse* out);
  // Polls TryTakeResponse until `timeout_s`; kTimeout (as 3104) when nothing came.
  Status WaitResponse(int64_t id, double timeout_s, UnitreeResponse* out);
  // Send (reply expected) + WaitResponse; timeout_s < 0 uses options.timeout_s.
  Status Call(int64_t api_id, const std::string& parameter, UnitreeResponse* out = nullptr,
              double timeout_s = -1.0);

  // Polls until a reader matches the request topic: kTimeout (as 3102) otherwise.
  Status WaitForMatchedReader(double timeout_s) const;
  uint32_t matched_readers() const;
  // Publications matched with the response reader (robots that can answer).
  uint32_t matched_responders() const;
  int64_t next_id() const { return next_id_; }
  const RequestClientOptions& options() const { return options_; }

 private:
  Status DrainResponses();
  // Ok with *found = false when the reply has not arrived; else as TryTakeResponse.
  Status Take(int64_t id, UnitreeResponse* out, bool* found);

  RequestClientOptions options_;
  Entity request_topic_, response_topic_, writer_, reader_;
  int64_t next_id_ = 1;
  std::map<int64_t, UnitreeResponse> pending_;  // by identity id
};

}  // namespace intentnav::dds
