// Internal helpers shared by the DDS adapters: return-code mapping, the QoS every
// endpoint uses, and topic/reader/writer creation that reports a Status.
#pragma once

#include <dds/dds.h>

#include <string>

#include "intentnav/core/status.h"
#include "intentnav/dds/entity.h"

namespace intentnav::dds::internal {

// Maps a negative dds_return_t to a Status (message: what + dds_strretcode text).
Status DdsError(dds_return_t rc, const std::string& what);

struct EndpointQos {
  bool reliable = true;  // ROS 2's default profile: reliable, volatile, keep last 10
  uint32_t depth = 10;
};

Status CreateTopic(dds_entity_t participant, const dds_topic_descriptor_t* descriptor,
                   const std::string& dds_name, Entity* topic);
Status CreateWriter(dds_entity_t participant, const Entity& topic, const EndpointQos& qos,
                    Entity* writer);
Status CreateReader(dds_entity_t participant, const Entity& topic, const EndpointQos& qos,
                    Entity* reader);

// Takes every sample waiting on `reader` in loaned batches and calls visit(const T&) for each
// valid one (loans are returned before the next batch). Only a take error is returned.
template <typename T, typename Visit>
Status TakeAll(dds_entity_t reader, const char* what, Visit&& visit) {
  constexpr int kBatch = 16;
  void* samples[kBatch] = {};
  dds_sample_info_t infos[kBatch];
  for (;;) {
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n < 0) return DdsError(n, std::string("dds_take(") + what + ")");
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data) visit(*static_cast<const T*>(samples[i]));
    }
    if (n > 0) (void)dds_return_loan(reader, samples, n);
    if (n < kBatch) return Status::Ok();
  }
}

// Publications (for a reader) or subscriptions (for a writer) seen on the endpoint's topic
// that did not match since the previous call: incompatible QoS on the endpoint, an
// inconsistent topic (same name, different type) on `topic`. Each is logged as a warning
// naming the topic and the first offending QoS policy; returns how many were new.
uint64_t TakeUnmatched(dds_entity_t endpoint, bool is_reader, dds_entity_t topic,
                       const std::string& dds_topic);

// Number of readers currently matched with `writer` (0 on error).
uint32_t MatchedReaders(dds_entity_t writer);

}  // namespace intentnav::dds::internal
