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

// Number of readers currently matched with `writer` (0 on error).
uint32_t MatchedReaders(dds_entity_t writer);

}  // namespace intentnav::dds::internal
