#include "intentnav/dds/request_client.h"

#include <chrono>
#include <cmath>
#include <thread>

#include "dds_util.h"
#include "intentnav/dds/unitree_api.h"
#include "unitree_api.h"

namespace intentnav::dds {
namespace {

double SteadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void SleepShort() { std::this_thread::sleep_for(std::chrono::microseconds(500)); }

}  // namespace

Status RequestClient::Open(const Participant& participant, const RequestClientOptions& options) {
  if (!participant.is_open()) return Status(StatusCode::kNotReady, "participant is not open");
  INTENTNAV_RETURN_IF_ERROR(unitree::ValidateServiceName(options.service));
  if (!(options.timeout_s >= 0.0) || !std::isfinite(options.timeout_s)) {
    return Status(StatusCode::kInvalidArgument, "timeout_s must be finite and >= 0");
  }
  if (options.response_depth == 0 || options.max_pending_responses == 0) {
    return Status(StatusCode::kInvalidArgument, "response_depth/max_pending_responses must be > 0");
  }
  Entity req_topic, resp_topic, writer, reader;
  const dds_entity_t p = participant.handle();
  INTENTNAV_RETURN_IF_ERROR(internal::CreateTopic(
      p, &unitree_api_msg_dds__Request__desc, unitree::RequestTopic(options.service), &req_topic));
  INTENTNAV_RETURN_IF_ERROR(internal::CreateTopic(p, &unitree_api_msg_dds__Response__desc,
                                                  unitree::ResponseTopic(options.service),
                                                  &resp_topic));
  INTENTNAV_RETURN_IF_ERROR(
      internal::CreateWriter(p, req_topic, internal::EndpointQos{true, 10}, &writer));
  INTENTNAV_RETURN_IF_ERROR(internal::CreateReader(
      p, resp_topic, internal::EndpointQos{true, options.response_depth}, &reader));
  writer_ = Entity();
  reader_ = Entity();
  request_topic_ = std::move(req_topic);
  response_topic_ = std::move(resp_topic);
  writer_ = std::move(writer);
  reader_ = std::move(reader);
  options_ = options;
  next_id_ = options.first_id;
  pending_.clear();
  return Status::Ok();
}

uint32_t RequestClient::matched_readers() const { return internal::MatchedReaders(writer_.get()); }

uint32_t RequestClient::matched_responders() const {
  if (!reader_.valid()) return 0;
  dds_subscription_matched_status_t st;
  if (dds_get_subscription_matched_status(reader_.get(), &st) < 0) return 0;
  return st.current_count;
}

Status RequestClient::WaitForMatchedReader(double timeout_s) const {
  if (!writer_.valid()) return Status(StatusCode::kNotReady, "client is not open");
  const double deadline = SteadyNow() + timeout_s;
  while (matched_readers() == 0) {
    if (SteadyNow() >= deadline) {
      return Status(StatusCode::kTimeout,
                    "unitree error 3102 (no matched reader): nobody reads " +
                        unitree::RequestTopic(options_.service) +
                        " (is the robot up, on this "
                        "interface and domain, and is the service name right?)");
    }
    SleepShort();
  }
  return Status::Ok();
}

Status RequestClient::Send(int64_t api_id, const std::string& parameter, bool noreply, int64_t* id,
                           const std::vector<uint8_t>& binary) {
  if (!writer_.valid()) return Status(StatusCode::kNotReady, "client is not open");
  if (options_.require_matched_reader && matched_readers() == 0) {
    return unitree::CodeToStatus(unitree::kErrNoMatchedReader,
                                 "nobody reads " + unitree::RequestTopic(options_.service) +
                                     " (api " + std::to_string(api_id) + " not sent)");
  }
  unitree_api_msg_dds__Request_ msg{};
  msg.header.identity.id = next_id_;
  msg.header.identity.api_id = api_id;
  msg.header.lease.id = options_.lease_id;
  msg.header.policy.priority = options_.priority;
  msg.header.policy.noreply = noreply;
  msg.parameter = const_cast<char*>(parameter.c_str());  // read-only by dds_write
  msg.binary._length = static_cast<uint32_t>(binary.size());
  msg.binary._maximum = msg.binary._length;
  msg.binary._buffer = const_cast<uint8_t*>(binary.data());
  msg.binary._release = false;
  const dds_return_t rc = dds_write(writer_.get(), &msg);
  if (rc < 0)
    return internal::DdsError(rc, "dds_write(Request_ api " + std::to_string(api_id) + ")");
  if (id != nullptr) *id = next_id_;
  ++next_id_;
  return Status::Ok();
}

Status RequestClient::DrainResponses() {
  INTENTNAV_RETURN_IF_ERROR(internal::TakeAll<unitree_api_msg_dds__Response_>(
      reader_.get(), "Response_", [&](const unitree_api_msg_dds__Response_& m) {
        // Replies to other clients' ids on the shared topic are kept too, but bounded.
        if (pending_.size() >= options_.max_pending_responses) pending_.erase(pending_.begin());
        UnitreeResponse r;
        r.id = m.header.identity.id;
        r.api_id = m.header.identity.api_id;
        r.code = m.header.status.code;
        r.data = m.data != nullptr ? m.data : "";
        r.binary.assign(m.binary._buffer, m.binary._buffer + m.binary._length);
        pending_[r.id] = std::move(r);
      }));
  return Status::Ok();
}

Status RequestClient::Take(int64_t id, UnitreeResponse* out, bool* found) {
  *found = false;
  if (out == nullptr) return Status(StatusCode::kNullArgument, "out is null");
  if (!reader_.valid()) return Status(StatusCode::kNotReady, "client is not open");
  INTENTNAV_RETURN_IF_ERROR(DrainResponses());
  auto it = pending_.find(id);
  if (it == pending_.end()) return Status::Ok();
  *found = true;
  *out = std::move(it->second);
  pending_.erase(it);
  return unitree::CodeToStatus(out->code, "request " + std::to_string(id) + " api " +
                                              std::to_string(out->api_id) +
                                              (out->data.empty() ? "" : ": " + out->data));
}

Status RequestClient::TryTakeResponse(int64_t id, UnitreeResponse* out) {
  bool found = false;
  Status s = Take(id, out, &found);
  if (!s.ok() || found) return s;
  return Status(StatusCode::kNotReady, "no response to request " + std::to_string(id) + " yet");
}

Status RequestClient::WaitResponse(int64_t id, double timeout_s, UnitreeResponse* out) {
  if (!std::isfinite(timeout_s) || timeout_s < 0.0) {
    return Status(StatusCode::kInvalidArgument, "timeout_s must be finite and >= 0");
  }
  const double deadline = SteadyNow() + timeout_s;
  for (;;) {
    bool found = false;
    Status s = Take(id, out, &found);
    if (!s.ok() || found) return s;
    if (SteadyNow() >= deadline) {
      return unitree::CodeToStatus(unitree::kErrTimeout, "no response to request " +
                                                             std::to_string(id) + " within " +
                                                             std::to_string(timeout_s) + " s");
    }
    SleepShort();
  }
}

Status RequestClient::Call(int64_t api_id, const std::string& parameter, UnitreeResponse* out,
                           double timeout_s) {
  UnitreeResponse local;
  UnitreeResponse* r = out != nullptr ? out : &local;
  int64_t id = 0;
  INTENTNAV_RETURN_IF_ERROR(Send(api_id, parameter, /*noreply=*/false, &id));
  return WaitResponse(id, timeout_s < 0.0 ? options_.timeout_s : timeout_s, r);
}

}  // namespace intentnav::dds
