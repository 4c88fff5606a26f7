// Non-blocking expedited SDO client for one CANopen node: a queue of read/write
// transactions, one outstanding at a time (an SDO server answers one request per channel),
// timed on the caller's clock. The owner reads the transport and hands every frame to
// HandleFrame(), because one bus carries replies for several nodes; Poll() sends queued
// requests and expires the outstanding one.
#pragma once

#include <cstdint>
#include <deque>
#include <string>

#include "intentnav/can/canopen_protocol.h"
#include "intentnav/can/frame_transport.h"
#include "intentnav/core/status.h"

namespace intentnav::can {

struct SdoClientOptions {
  double timeout = 0.1;        // s per try without a reply
  int retries = 2;             // extra tries after the first timeout (0 = one try only)
  std::size_t max_queue = 64;  // queued + outstanding transactions before kBufferTooSmall
};

struct SdoResult {
  uint64_t id = 0;   // as returned by Read()/Write()
  uint32_t tag = 0;  // caller's label, passed through
  bool write = false;
  uint16_t index = 0;
  uint8_t subindex = 0;
  // kOk; kTimeout (no reply after every try); kIo (the server aborted, the message names
  // the abort code); kInvalidArgument (a reply for another object or of the wrong kind);
  // kNotReady / kBufferTooSmall (the request could not be sent); kInternal (Cancel()).
  Status status;
  uint32_t value = 0;  // read: the data (size-unspecified replies give all 4 bytes)
  uint8_t size = 0;    // read: data bytes reported by the server (0 = not indicated)
  int tries = 0;
  double finished = 0.0;  // caller clock
};

class SdoClient {
 public:
  // transport is not owned and must outlive the client.
  SdoClient(FrameTransport* transport, uint8_t node, const SdoClientOptions& options = {});

  // Queues a transaction; it goes out on the next Poll() (or right after the previous one
  // completes). kInvalidArgument for size outside 1..4 or a value wider than size,
  // kBufferTooSmall when max_queue transactions are already pending.
  Status Read(uint16_t index, uint8_t subindex, uint32_t tag = 0, uint64_t* id = nullptr);
  Status Write(uint16_t index, uint8_t subindex, uint32_t value, uint8_t size, uint32_t tag = 0,
               uint64_t* id = nullptr);
  // For streamed setpoints: a write to the same object that is queued but not yet sent
  // takes the new value (its id and tag stay) instead of queueing another, so a slow SDO
  // path carries the newest command rather than a growing backlog of stale ones.
  Status WriteLatest(uint16_t index, uint8_t subindex, uint32_t value, uint8_t size,
                     uint32_t tag = 0, uint64_t* id = nullptr);

  // Offers one received frame. Returns true when it was an SDO reply from this node
  // (consumed, even if malformed: *error then says why and the transaction, if any, fails).
  bool HandleFrame(const CanFrame& frame, double now, Status* error = nullptr);
  // Sends the next queued request and handles the outstanding one's timeout/retries.
  // Returns a send failure (the transaction is then completed with that status).
  Status Poll(double now);

  // Completed transactions in completion order; false when none is waiting.
  bool PopResult(SdoResult* result);
  // Drops the queue and the outstanding transaction (each completes with kInternal
  // "cancelled"), e.g. after the node rebooted and forgot the conversation.
  void Cancel(double now);

  uint8_t node() const { return node_; }
  bool idle() const { return queue_.empty() && !outstanding_; }
  std::size_t pending() const { return queue_.size() + (outstanding_ ? 1 : 0); }
  std::size_t results_waiting() const { return results_.size(); }
  // Replies with nothing outstanding, or late duplicates of the previous retried transaction.
  uint64_t unexpected_replies() const { return unexpected_; }
  const SdoClientOptions& options() const { return opt_; }

 private:
  struct Transaction {
    uint64_t id = 0;
    uint32_t tag = 0;
    canopen::SdoMessage request;
    int tries = 0;
    double sent = 0.0;
  };
  Status Enqueue(const canopen::SdoMessage& request, uint32_t tag, uint64_t* id);
  Status SendCurrent(double now);
  void Complete(Status status, uint32_t value, uint8_t size, double now);
  std::string Describe(const Transaction& t) const;

  FrameTransport* transport_;
  uint8_t node_;
  SdoClientOptions opt_;
  std::deque<Transaction> queue_;
  bool outstanding_ = false;
  Transaction current_;
  std::deque<SdoResult> results_;
  uint64_t next_id_ = 1;
  uint64_t unexpected_ = 0;
  bool has_stale_ = false;  // the previous transaction may still be answered late
  uint16_t stale_index_ = 0;
  uint8_t stale_subindex_ = 0;
};

}  // namespace intentnav::can
