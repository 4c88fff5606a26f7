#include "intentnav/dds/ros_names.h"

#include <cctype>

namespace intentnav::dds {

Status RosTopicToDds(const std::string& ros_name, std::string* dds_name) {
  if (dds_name == nullptr) return Status(StatusCode::kNullArgument, "dds_name is null");
  auto bad = [&ros_name](const char* why) {
    return Status(StatusCode::kInvalidArgument, "ROS topic '" + ros_name + "': " + why);
  };
  if (ros_name.size() < 2 || ros_name[0] != '/') return bad("must be absolute, e.g. /way_point");
  if (ros_name.back() == '/') return bad("must not end with '/'");
  bool segment_start = true;
  for (std::size_t i = 1; i < ros_name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(ros_name[i]);
    if (c == '/') {
      if (segment_start) return bad("empty segment");
      segment_start = true;
      continue;
    }
    if (!(std::isalnum(c) || c == '_')) return bad("only [A-Za-z0-9_/] allowed");
    if (segment_start && std::isdigit(c)) return bad("a segment must not start with a digit");
    segment_start = false;
  }
  *dds_name = "rt" + ros_name;
  return Status::Ok();
}

}  // namespace intentnav::dds
