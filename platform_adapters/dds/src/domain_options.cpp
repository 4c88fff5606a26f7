#include "intentnav/dds/domain_options.h"

#include <arpa/inet.h>
#include <net/if.h>

#include <cctype>

namespace intentnav::dds {
namespace {

bool HasXmlMarkup(const std::string& s) { return s.find_first_of("<>&\"'") != std::string::npos; }

bool IsIpv4(const std::string& s) {
  in_addr a;
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

Status ValidateInterfaceName(const std::string& name) {
  if (name.empty() || IsIpv4(name)) return Status::Ok();
  if (name.size() >= IF_NAMESIZE) {
    return Status(StatusCode::kInvalidArgument, "network_interface '" + name + "' is longer than " +
                                                    std::to_string(IF_NAMESIZE - 1) +
                                                    " characters");
  }
  for (char c : name) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (!(std::isalnum(u) || c == '_' || c == '-' || c == '.' || c == ':' || c == '@')) {
      return Status(StatusCode::kInvalidArgument,
                    "network_interface '" + name + "' contains an invalid character");
    }
  }
  // Checked here because Cyclone only logs "unknown interface" and fails domain creation
  // with a generic error.
  if (if_nametoindex(name.c_str()) == 0) {
    return Status(StatusCode::kInvalidArgument,
                  "network_interface '" + name + "' does not exist on this host");
  }
  return Status::Ok();
}

}  // namespace

DomainOptions DomainOptions::Loopback(uint32_t domain_id) {
  DomainOptions o;
  o.domain_id = domain_id;
  o.network_interface = "lo";
  o.allow_multicast = false;
  o.peers = {"127.0.0.1"};
  return o;
}

Status ValidateDomainOptions(const DomainOptions& options) {
  if (options.domain_id > kMaxDomainId) {
    return Status(StatusCode::kInvalidArgument, "domain_id " + std::to_string(options.domain_id) +
                                                    " > " + std::to_string(kMaxDomainId));
  }
  INTENTNAV_RETURN_IF_ERROR(ValidateInterfaceName(options.network_interface));
  if (HasXmlMarkup(options.discovery_tag)) {
    return Status(StatusCode::kInvalidArgument, "discovery_tag holds XML markup");
  }
  for (const std::string& peer : options.peers) {
    if (peer.empty() || HasXmlMarkup(peer) || peer.find_first_of(" \t\r\n") != std::string::npos) {
      return Status(StatusCode::kInvalidArgument, "peer '" + peer + "' is not an address");
    }
  }
  return Status::Ok();
}

Status BuildCycloneXml(const DomainOptions& options, std::string* xml) {
  if (xml == nullptr) return Status(StatusCode::kNullArgument, "xml is null");
  INTENTNAV_RETURN_IF_ERROR(ValidateDomainOptions(options));
  std::string s = "<CycloneDDS><Domain id=\"any\"><General>";
  if (!options.network_interface.empty()) {
    const char* attr = IsIpv4(options.network_interface) ? "address" : "name";
    s += std::string("<Interfaces><NetworkInterface ") + attr + "=\"" + options.network_interface +
         "\"/></Interfaces>";
  }
  s += std::string("<AllowMulticast>") + (options.allow_multicast ? "default" : "false") +
       "</AllowMulticast>";
  s += "</General><Discovery>";
  // Unicast discovery needs predictable ports: an automatic participant index lets peers
  // probe the first few indices on each address.
  if (!options.allow_multicast || !options.peers.empty()) {
    s += "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>32"
         "</MaxAutoParticipantIndex>";
  }
  if (!options.peers.empty()) {
    s += "<Peers>";
    for (const std::string& peer : options.peers) s += "<Peer address=\"" + peer + "\"/>";
    s += "</Peers>";
  }
  if (!options.discovery_tag.empty()) s += "<Tag>" + options.discovery_tag + "</Tag>";
  s += "</Discovery>";
  s += options.extra_xml;
  s += "</Domain></CycloneDDS>";
  *xml = std::move(s);
  return Status::Ok();
}

}  // namespace intentnav::dds
