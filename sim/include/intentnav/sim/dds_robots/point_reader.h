// A ROS-side reader of geometry_msgs/PointStamped (rt/way_point, rt/vlm_target_reached),
// what the CMU local planner subscribes to, on the adapters' generated type.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <string>

#include "intentnav/core/status.h"
#include "intentnav/dds/participant.h"

namespace intentnav::sim::dds_robots {

struct StampedPoint {
  double stamp = 0.0;
  std::string frame_id;
  double x = 0.0, y = 0.0, z = 0.0;
};

class PointReader {
 public:
  PointReader() = default;
  ~PointReader();
  PointReader(const PointReader&) = delete;
  PointReader& operator=(const PointReader&) = delete;

  // ros_topic e.g. "/way_point"; reliable, keep last `depth` (ROS 2's default profile).
  Status Open(const dds::Participant& participant, const std::string& ros_topic,
              uint32_t depth = 10);
  // Takes everything pending; *newest gets the last one. Returns the number taken.
  int TakeNewest(StampedPoint* newest);
  uint64_t received() const { return received_; }
  // Writers matched on the topic now.
  uint32_t matched_writers() const;

 private:
  dds_entity_t topic_ = 0, reader_ = 0;
  uint64_t received_ = 0;
};

}  // namespace intentnav::sim::dds_robots
