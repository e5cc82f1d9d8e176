#pragma once
// Participant: one DDS domain participant (the process's entry into a DDS domain), owned RAII.
// Creating one first makes sure a loopback-safe configuration is in force (ensureDdsConfig), so no
// canyon program ever starts Cyclone DDS with its default, multicasting configuration.
#include <dds/dds.h>

#include "idl/entity.h"

namespace canyon {

class Participant {
 public:
  // domain: DDS domain id (0..232 with the default port mapping). Throws DdsError on failure.
  explicit Participant(dds_domainid_t domain = 0);

  dds_entity_t handle() const { return entity_.get(); }
  dds_domainid_t domain() const { return domain_; }

 private:
  Entity entity_;
  dds_domainid_t domain_;
};

}  // namespace canyon
