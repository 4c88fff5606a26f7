#include "intentnav/sim/dds_robots/point_reader.h"

#include "intentnav/dds/ros_names.h"
#include "ros2_msgs.h"

namespace intentnav::sim::dds_robots {

PointReader::~PointReader() {
  if (reader_ > 0) dds_delete(reader_);
  if (topic_ > 0) dds_delete(topic_);
}

Status PointReader::Open(const dds::Participant& participant, const std::string& ros_topic,
                         uint32_t depth) {
  if (!participant.is_open()) return Status(StatusCode::kNotReady, "participant is not open");
  std::string name;
  INTENTNAV_RETURN_IF_ERROR(dds::RosTopicToDds(ros_topic, &name));
  topic_ = dds_create_topic(participant.handle(), &geometry_msgs_msg_dds__PointStamped__desc,
                            name.c_str(), nullptr, nullptr);
  if (topic_ < 0) return Status(StatusCode::kIo, "dds_create_topic(" + name + ") failed");
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, static_cast<int32_t>(depth));
  reader_ = dds_create_reader(participant.handle(), topic_, qos, nullptr);
  dds_delete_qos(qos);
  if (reader_ < 0) return Status(StatusCode::kIo, "dds_create_reader(" + name + ") failed");
  return Status::Ok();
}

uint32_t PointReader::matched_writers() const {
  dds_subscription_matched_status_t st{};
  if (reader_ <= 0 || dds_get_subscription_matched_status(reader_, &st) != DDS_RETCODE_OK) return 0;
  return st.current_count;
}

int PointReader::TakeNewest(StampedPoint* newest) {
  int n = 0;
  geometry_msgs_msg_dds__PointStamped_ msg{};
  void* ptr = &msg;
  dds_sample_info_t info;
  while (dds_take(reader_, &ptr, &info, 1, 1) == 1) {
    if (info.valid_data) {
      ++n;
      ++received_;
      if (newest != nullptr) {
        newest->stamp = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec;
        newest->frame_id = msg.header.frame_id != nullptr ? msg.header.frame_id : "";
        newest->x = msg.point.x;
        newest->y = msg.point.y;
        newest->z = msg.point.z;
      }
    }
    dds_sample_free(&msg, &geometry_msgs_msg_dds__PointStamped__desc, DDS_FREE_CONTENTS);
    msg = {};
  }
  return n;
}

}  // namespace intentnav::sim::dds_robots
