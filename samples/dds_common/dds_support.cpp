#include "dds_support.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace intentnav::samples {

dds::DomainOptions SimDomain(uint32_t domain_id, const std::string& sample) {
  dds::DomainOptions o = dds::DomainOptions::Loopback(domain_id);
  const auto ns = std::chrono::steady_clock::now().time_since_epoch().count();
  o.discovery_tag = "intentnav-" + sample + "-" + std::to_string(getpid()) + "-" +
                    std::to_string(static_cast<long long>(ns % 1000000007));
  // Outside subscribers see nothing of the simulation unless they use the same tag.
  std::printf(
      "%s: simulation on loopback domain %u, discovery tag %s (an outside subscriber "
      "needs <Tag>%s</Tag> in its Cyclone <Discovery> to see it)\n",
      sample.c_str(), domain_id, o.discovery_tag.c_str(), o.discovery_tag.c_str());
  return o;
}

Status ResolveNetworkInterface(const std::string& name_or_address, std::string* interface_name) {
  in_addr want{};
  if (inet_pton(AF_INET, name_or_address.c_str(), &want) != 1) {
    *interface_name = name_or_address;  // a name: DomainOptions validates it
    return Status::Ok();
  }
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return Status(StatusCode::kIo, "getifaddrs failed");
  std::string exact, subnet;
  for (ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET || i->ifa_netmask == nullptr)
      continue;
    const uint32_t a = reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr.s_addr;
    const uint32_t m = reinterpret_cast<sockaddr_in*>(i->ifa_netmask)->sin_addr.s_addr;
    if (a == want.s_addr) exact = i->ifa_name;
    if ((a & m) == (want.s_addr & m) && subnet.empty()) subnet = i->ifa_name;
  }
  freeifaddrs(list);
  if (exact.empty() && subnet.empty())
    return Status(StatusCode::kInvalidArgument,
                  "no local interface holds or reaches " + name_or_address);
  *interface_name = exact.empty() ? subnet : exact;
  return Status::Ok();
}

}  // namespace intentnav::samples
