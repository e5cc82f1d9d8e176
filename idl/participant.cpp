#include "idl/participant.h"

#include <string>

#include "idl/dds_config.h"
#include "idl/dds_error.h"

namespace canyon {

Participant::Participant(dds_domainid_t domain) : domain_(domain) {
  (void)ensureDdsConfig();
  entity_ = Entity(checkDds(dds_create_participant(domain, nullptr, nullptr),
                            "dds_create_participant(domain " + std::to_string(domain) + ")"));
}

}  // namespace canyon
