// Participant: a DDS domain participant on a domain configured from DomainOptions.
// Cyclone allows one instance of a domain id per process, so participants on the same id
// share it (reference counted); a second participant asking for a different configuration
// of a live domain is refused rather than silently getting the first one's.
#pragma once

#include <dds/dds.h>

#include <string>

#include "intentnav/core/status.h"
#include "intentnav/dds/domain_options.h"

namespace intentnav::dds {

class Participant {
 public:
  Participant() = default;
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // kInvalidArgument for bad options or a conflicting configuration of a live domain,
  // kIo when Cyclone refuses the domain or the participant (with its return code text).
  Status Open(const DomainOptions& options);
  void Close();

  bool is_open() const { return handle_ > 0; }
  dds_entity_t handle() const { return handle_; }
  uint32_t domain_id() const { return domain_id_; }
  const std::string& xml() const { return xml_; }

 private:
  dds_entity_t handle_ = 0;
  uint32_t domain_id_ = 0;
  std::string xml_;
};

}  // namespace intentnav::dds
