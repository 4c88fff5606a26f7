// DomainOptions: which DDS domain and network a participant joins, rendered as a Cyclone
// DDS XML configuration. Robots sit on a fixed NIC (Unitree: 192.168.123.0/24), and
// Cyclone picking the wrong one silently breaks discovery, so the interface is explicit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "intentnav/core/status.h"

namespace intentnav::dds {

// Highest domain id the default DDSI port mapping (7400 + 250 * id + offsets) allows.
constexpr uint32_t kMaxDomainId = 232;

struct DomainOptions {
  uint32_t domain_id = 0;          // ROS 2 and Unitree robots default to 0
  std::string network_interface;   // e.g. "eth0", "lo"; empty: Cyclone chooses
  bool allow_multicast = true;     // off: discovery only through `peers`
  std::vector<std::string> peers;  // unicast discovery addresses ("127.0.0.1", "192.168.123.161")
  // Cyclone discovery tag: participants only discover peers with the same tag. Keeps
  // concurrent test runs on one host apart; leave empty to talk to ROS 2 / Unitree peers.
  std::string discovery_tag;
  std::string extra_xml;  // inserted verbatim inside <Domain> (caller's responsibility)

  // Loopback-only settings for tests and single-host samples: "lo", no multicast, peer
  // 127.0.0.1.
  static DomainOptions Loopback(uint32_t domain_id);
};

// kInvalidArgument naming the field: domain id > kMaxDomainId, an interface name that is
// malformed or does not exist on this host, a peer or tag that holds XML markup.
Status ValidateDomainOptions(const DomainOptions& options);

// The <CycloneDDS> document for dds_create_domain(); validates first.
Status BuildCycloneXml(const DomainOptions& options, std::string* xml);

}  // namespace intentnav::dds
