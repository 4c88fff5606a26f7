// Shared by the DDS samples (quadruped_go2, humanoid_g1, ros2_waypoints): the loopback
// domain with a per-process discovery tag, and --network-interface resolution.
#pragma once

#include <string>

#include "intentnav/dds/domain_options.h"
#include "sample_support.h"

namespace intentnav::samples {

// Loopback domain for an in-process sim with a discovery tag unique to this process, so
// parallel runs (ctest -j) never discover each other. Also hides the sim from outside
// subscribers, so the tag is printed for one that wants to watch.
dds::DomainOptions SimDomain(uint32_t domain_id, const std::string& sample);

// --network-interface accepts an interface name ("eth0") or an IPv4 address: this host's
// address on the robot network, or any address of that subnet (e.g. the robot's
// 192.168.123.161), resolved to the local interface holding it. kInvalidArgument if none.
Status ResolveNetworkInterface(const std::string& name_or_address, std::string* interface_name);

}  // namespace intentnav::samples
