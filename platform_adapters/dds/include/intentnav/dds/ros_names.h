// ROS 2 topic names on DDS: rmw_cyclonedds maps ROS topic "/way_point" to DDS topic
// "rt/way_point" (prefix "rt" for topics).
#pragma once

#include <string>

#include "intentnav/core/status.h"

namespace intentnav::dds {

// ros_name must be absolute ("/a/b"): segments of [A-Za-z0-9_], not starting with a digit,
// no empty segment, no trailing '/'. Otherwise kInvalidArgument.
Status RosTopicToDds(const std::string& ros_name, std::string* dds_name);

}  // namespace intentnav::dds
