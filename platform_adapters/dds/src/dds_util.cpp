#include "dds_util.h"

#include "intentnav/core/log.h"

namespace intentnav::dds::internal {
namespace {

dds_qos_t* MakeQos(const EndpointQos& q) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, static_cast<int32_t>(q.depth));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  // Pinned: ROS 2 (rmw_cyclonedds) and Unitree peers speak XCDR1 only.
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  // XTypes assignability instead of identical type ids: rosidl-style IDL declares fixed
  // arrays through typedefs (double__36), idlc-generated peers an inline array; the two
  // are the same wire type and must match. Bounds are not compared (ROS 2 peers differ in
  // none on the wire, and older ones send no type information).
  dds_qset_type_consistency(qos, DDS_TYPE_CONSISTENCY_ALLOW_TYPE_COERCION, true, true, false, false,
                            false);
  return qos;
}

}  // namespace

Status DdsError(dds_return_t rc, const std::string& what) {
  const std::string msg = what + ": " + dds_strretcode(rc);
  switch (rc) {
    case DDS_RETCODE_BAD_PARAMETER:
    case DDS_RETCODE_INCONSISTENT_POLICY:
      return Status(StatusCode::kInvalidArgument, msg);
    case DDS_RETCODE_TIMEOUT:
      return Status(StatusCode::kTimeout, msg);
    case DDS_RETCODE_OUT_OF_RESOURCES:
      return Status(StatusCode::kOutOfMemory, msg);
    case DDS_RETCODE_NOT_ENABLED:
    case DDS_RETCODE_PRECONDITION_NOT_MET:
      return Status(StatusCode::kNotReady, msg);
    default:
      return Status(StatusCode::kIo, msg);
  }
}

Status CreateTopic(dds_entity_t participant, const dds_topic_descriptor_t* descriptor,
                   const std::string& dds_name, Entity* topic) {
  const dds_entity_t t =
      dds_create_topic(participant, descriptor, dds_name.c_str(), nullptr, nullptr);
  if (t < 0) return DdsError(t, "dds_create_topic(" + dds_name + ")");
  topic->Reset(t);
  return Status::Ok();
}

Status CreateWriter(dds_entity_t participant, const Entity& topic, const EndpointQos& q,
                    Entity* writer) {
  dds_qos_t* qos = MakeQos(q);
  const dds_entity_t w = dds_create_writer(participant, topic.get(), qos, nullptr);
  dds_delete_qos(qos);
  if (w < 0) return DdsError(w, "dds_create_writer");
  writer->Reset(w);
  return Status::Ok();
}

Status CreateReader(dds_entity_t participant, const Entity& topic, const EndpointQos& q,
                    Entity* reader) {
  dds_qos_t* qos = MakeQos(q);
  const dds_entity_t r = dds_create_reader(participant, topic.get(), qos, nullptr);
  dds_delete_qos(qos);
  if (r < 0) return DdsError(r, "dds_create_reader");
  reader->Reset(r);
  return Status::Ok();
}

namespace {

const char* PolicyName(uint32_t id) {
  switch (id) {
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case DDS_HISTORY_QOS_POLICY_ID:
      return "HISTORY";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return "LIVELINESS";
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return "OWNERSHIP";
    case DDS_PARTITION_QOS_POLICY_ID:
      return "PARTITION";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID:
      return "TYPE_CONSISTENCY";
    default:
      return "another policy";
  }
}

}  // namespace

uint64_t TakeUnmatched(dds_entity_t endpoint, bool is_reader, dds_entity_t topic,
                       const std::string& dds_topic) {
  uint64_t fresh = 0;
  const char* seen = is_reader ? "a publication" : "a subscription";
  int32_t change = 0;
  uint32_t policy = 0;
  if (is_reader) {
    dds_requested_incompatible_qos_status_t st{};
    if (dds_get_requested_incompatible_qos_status(endpoint, &st) >= 0) {
      change = st.total_count_change;
      policy = st.last_policy_id;
    }
  } else {
    dds_offered_incompatible_qos_status_t st{};
    if (dds_get_offered_incompatible_qos_status(endpoint, &st) >= 0) {
      change = st.total_count_change;
      policy = st.last_policy_id;
    }
  }
  if (change > 0) {
    fresh += static_cast<uint64_t>(change);
    Log(LogLevel::kWarn, std::string("dds: ") + seen + " on " + dds_topic +
                             " was seen but does not match: incompatible QoS (" +
                             PolicyName(policy) + ")");
  }
  dds_inconsistent_topic_status_t it{};
  if (dds_get_inconsistent_topic_status(topic, &it) >= 0 && it.total_count_change > 0) {
    fresh += static_cast<uint64_t>(it.total_count_change);
    Log(LogLevel::kWarn, std::string("dds: ") + seen + " on " + dds_topic +
                             " was seen but does not match: inconsistent topic (another type)");
  }
  return fresh;
}

uint32_t MatchedReaders(dds_entity_t writer) {
  dds_publication_matched_status_t st;
  if (dds_get_publication_matched_status(writer, &st) < 0) return 0;
  return st.current_count;
}

}  // namespace intentnav::dds::internal
