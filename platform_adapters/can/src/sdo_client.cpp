#include "intentnav/can/sdo_client.h"

#include <cstdio>
#include <utility>

namespace intentnav::can {

using canopen::SdoCommand;
using canopen::SdoDirection;
using canopen::SdoMessage;

SdoClient::SdoClient(FrameTransport* transport, uint8_t node, const SdoClientOptions& options)
    : transport_(transport), node_(node), opt_(options) {}

std::string SdoClient::Describe(const Transaction& t) const {
  char buf[64];
  std::snprintf(buf, sizeof buf, "SDO %s 0x%04X:%02X node %u",
                t.request.command == SdoCommand::kDownloadRequest ? "write" : "read",
                t.request.index, t.request.subindex, static_cast<unsigned>(node_));
  return buf;
}

Status SdoClient::Enqueue(const SdoMessage& request, uint32_t tag, uint64_t* id) {
  if (pending() >= opt_.max_queue) {
    return Status(StatusCode::kBufferTooSmall, "SDO node " + std::to_string(node_) + ": " +
                                                   std::to_string(pending()) +
                                                   " transactions already pending");
  }
  // Encoding now validates size/value/node, so a bad request fails at the call site.
  CanFrame probe;
  INTENTNAV_RETURN_IF_ERROR(canopen::EncodeSdo(SdoDirection::kRequest, node_, request, &probe));
  Transaction t;
  t.id = next_id_++;
  t.tag = tag;
  t.request = request;
  queue_.push_back(t);
  if (id != nullptr) *id = t.id;
  return Status::Ok();
}

Status SdoClient::Read(uint16_t index, uint8_t subindex, uint32_t tag, uint64_t* id) {
  return Enqueue(canopen::SdoRead(index, subindex), tag, id);
}

Status SdoClient::Write(uint16_t index, uint8_t subindex, uint32_t value, uint8_t size,
                        uint32_t tag, uint64_t* id) {
  if (size < 1 || size > 4) {
    return Status(StatusCode::kInvalidArgument, "SDO node " + std::to_string(node_) +
                                                    ": write size " + std::to_string(size) +
                                                    " outside 1..4");
  }
  return Enqueue(canopen::SdoWrite(index, subindex, value, size), tag, id);
}

Status SdoClient::WriteLatest(uint16_t index, uint8_t subindex, uint32_t value, uint8_t size,
                              uint32_t tag, uint64_t* id) {
  for (Transaction& t : queue_) {
    const SdoMessage& q = t.request;
    if (q.command == SdoCommand::kDownloadRequest && q.index == index && q.subindex == subindex &&
        q.size == size) {
      const SdoMessage m = canopen::SdoWrite(index, subindex, value, size);
      CanFrame probe;
      INTENTNAV_RETURN_IF_ERROR(canopen::EncodeSdo(SdoDirection::kRequest, node_, m, &probe));
      t.request = m;
      if (id != nullptr) *id = t.id;
      return Status::Ok();
    }
  }
  return Write(index, subindex, value, size, tag, id);
}

Status SdoClient::SendCurrent(double now) {
  CanFrame f;
  Status s = canopen::EncodeSdo(SdoDirection::kRequest, node_, current_.request, &f);
  if (s.ok()) {
    s = transport_ == nullptr ? Status(StatusCode::kNullArgument, "SDO: transport is null")
                              : transport_->Send(f);
  }
  ++current_.tries;
  current_.sent = now;
  if (!s.ok()) {
    Status failed(s.code(), Describe(current_) + ": send failed: " + s.message());
    Complete(failed, 0, 0, now);
    return failed;
  }
  return Status::Ok();
}

void SdoClient::Complete(Status status, uint32_t value, uint8_t size, double now) {
  SdoResult r;
  r.id = current_.id;
  r.tag = current_.tag;
  r.write = current_.request.command == SdoCommand::kDownloadRequest;
  r.index = current_.request.index;
  r.subindex = current_.request.subindex;
  r.status = std::move(status);
  r.value = value;
  r.size = size;
  r.tries = current_.tries;
  r.finished = now;
  results_.push_back(std::move(r));
  outstanding_ = false;
  // Only a transaction that was sent more than once (or never answered) can still draw a
  // reply after it completed.
  has_stale_ = current_.tries > 1 || results_.back().status.code() == StatusCode::kTimeout;
  stale_index_ = current_.request.index;
  stale_subindex_ = current_.request.subindex;
}

Status SdoClient::Poll(double now) {
  if (outstanding_ && now - current_.sent >= opt_.timeout - 1e-9) {
    if (current_.tries <= opt_.retries) {
      INTENTNAV_RETURN_IF_ERROR(SendCurrent(now));  // same request again: SDO is idempotent
    } else {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3g", opt_.timeout);
      Complete(
          Status(StatusCode::kTimeout, Describe(current_) + ": no reply within " + buf + " s (" +
                                           std::to_string(current_.tries) + " tries)"),
          0, 0, now);
    }
  }
  Status first;
  while (!outstanding_ && !queue_.empty()) {
    current_ = queue_.front();
    queue_.pop_front();
    outstanding_ = true;
    Status s = SendCurrent(now);  // on failure the transaction completes; try the next one
    if (!s.ok() && first.ok()) first = s;
  }
  return first;
}

bool SdoClient::HandleFrame(const CanFrame& f, double now, Status* error) {
  if (f.extended || f.remote || f.id != canopen::kSdoTxBase + node_) return false;
  SdoDirection dir;
  uint8_t node = 0;
  SdoMessage m;
  Status s = canopen::DecodeSdo(f, &dir, &node, &m);
  if (!outstanding_) {
    ++unexpected_;  // a late reply after a timeout, or someone else's client
    if (error != nullptr) *error = s;
    return true;
  }
  if (!s.ok()) {
    // A garbled reply ends the transaction: retrying could repeat a write the server did.
    Status failed(s.code(), Describe(current_) + ": bad reply: " + s.message());
    if (error != nullptr) *error = failed;
    Complete(failed, 0, 0, now);
    (void)Poll(now);
    return true;
  }
  const bool write = current_.request.command == SdoCommand::kDownloadRequest;
  const bool other_object =
      m.index != current_.request.index || m.subindex != current_.request.subindex;
  if (other_object && has_stale_ && m.index == stale_index_ && m.subindex == stale_subindex_) {
    // A late or duplicate answer to the previous, retried/timed-out transaction: not ours.
    ++unexpected_;
    if (error != nullptr) *error = Status::Ok();
    return true;
  }
  char obj[16];
  std::snprintf(obj, sizeof obj, "0x%04X:%02X", m.index, m.subindex);
  if (m.command == SdoCommand::kAbort) {
    // Some servers abort an unknown request with index 0: the abort still ends ours.
    Complete(Status(StatusCode::kIo,
                    Describe(current_) + " aborted: " + canopen::DescribeAbort(m.value)),
             0, 0, now);
  } else if (other_object) {
    Complete(Status(StatusCode::kInvalidArgument,
                    Describe(current_) + ": reply is for " + obj + " (" + ToString(f) + ")"),
             0, 0, now);
  } else if (write && m.command == SdoCommand::kDownloadAck) {
    Complete(Status::Ok(), 0, 0, now);
  } else if (!write && m.command == SdoCommand::kUploadReply) {
    Complete(Status::Ok(), m.value, m.size, now);
  } else {
    Complete(Status(StatusCode::kInvalidArgument,
                    Describe(current_) + ": reply of the wrong kind (" + ToString(f) + ")"),
             0, 0, now);
  }
  if (error != nullptr) *error = Status::Ok();
  (void)Poll(now);  // next request right away: the enable chain is a series of SDOs
  return true;
}

bool SdoClient::PopResult(SdoResult* result) {
  if (results_.empty() || result == nullptr) return false;
  *result = std::move(results_.front());
  results_.pop_front();
  return true;
}

void SdoClient::Cancel(double now) {
  const bool was_sent = outstanding_;
  const Transaction sent = current_;
  if (outstanding_) {
    Complete(Status(StatusCode::kInternal, Describe(current_) + ": cancelled"), 0, 0, now);
  }
  while (!queue_.empty()) {
    current_ = queue_.front();
    queue_.pop_front();
    Complete(Status(StatusCode::kInternal, Describe(current_) + ": cancelled"), 0, 0, now);
  }
  if (was_sent) {
    // The server may still answer the request that was on the wire.
    has_stale_ = true;
    stale_index_ = sent.request.index;
    stale_subindex_ = sent.request.subindex;
  }
}

}  // namespace intentnav::can
