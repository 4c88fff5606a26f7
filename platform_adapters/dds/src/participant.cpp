#include "intentnav/dds/participant.h"

#include <map>
#include <mutex>

#include "dds_util.h"

namespace intentnav::dds {
namespace {

struct DomainRecord {
  dds_entity_t domain = 0;  // 0: created by another library of this process (joined)
  std::string xml;
  int users = 0;
};

std::mutex& RegistryMutex() {
  static std::mutex mu;
  return mu;
}

std::map<uint32_t, DomainRecord>& Registry() {
  static std::map<uint32_t, DomainRecord> domains;
  return domains;
}

}  // namespace

Participant::~Participant() { Close(); }

Status Participant::Open(const DomainOptions& options) {
  if (is_open()) return Status(StatusCode::kNotReady, "participant is already open");
  std::string xml;
  INTENTNAV_RETURN_IF_ERROR(BuildCycloneXml(options, &xml));

  std::lock_guard<std::mutex> lock(RegistryMutex());
  auto& registry = Registry();
  auto it = registry.find(options.domain_id);
  if (it != registry.end() && it->second.xml != xml) {
    return Status(StatusCode::kInvalidArgument,
                  "domain " + std::to_string(options.domain_id) +
                      " is already live in this process with a different configuration");
  }
  bool created = false;
  if (it == registry.end()) {
    dds_entity_t domain = dds_create_domain(options.domain_id, xml.c_str());
    if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) {
      // Another library of this process (each SDK library has its own registry: the
      // simulated robots' and the adapters') created the domain: join it. Its settings are
      // that library's; the SDK's libraries document that they must be the same.
      domain = 0;
    } else if (domain < 0) {
      return Status(StatusCode::kIo, "dds_create_domain(" + std::to_string(options.domain_id) +
                                         "): " + dds_strretcode(domain));
    }
    it = registry.emplace(options.domain_id, DomainRecord{domain, xml, 0}).first;
    created = true;
  }
  const dds_entity_t p = dds_create_participant(options.domain_id, nullptr, nullptr);
  if (p < 0) {
    if (created) {
      if (it->second.domain > 0) (void)dds_delete(it->second.domain);
      registry.erase(it);
    }
    return Status(StatusCode::kIo, std::string("dds_create_participant: ") + dds_strretcode(p));
  }
  ++it->second.users;
  handle_ = p;
  domain_id_ = options.domain_id;
  xml_ = std::move(xml);
  return Status::Ok();
}

void Participant::Close() {
  if (!is_open()) return;
  std::lock_guard<std::mutex> lock(RegistryMutex());
  (void)dds_delete(handle_);
  handle_ = 0;
  auto& registry = Registry();
  auto it = registry.find(domain_id_);
  if (it != registry.end() && --it->second.users <= 0) {
    // Last user: deleting the domain frees its sockets and threads (a joined domain is
    // its creator's to delete).
    if (it->second.domain > 0) (void)dds_delete(it->second.domain);
    registry.erase(it);
  }
}

}  // namespace intentnav::dds
