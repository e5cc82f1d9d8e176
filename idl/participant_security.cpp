#include "idl/participant_security.h"

#include <cstring>

#include "idl/dds_error.h"
#include "idl/entity.h"

namespace canyon {

namespace {

std::string property(const dds_qos_t* qos, const char* name) {
  char* value = nullptr;
  if (!qos || !dds_qget_prop(qos, name, &value) || !value) return {};
  std::string text(value);
  dds_free(value);
  return text;
}

}  // namespace

ParticipantSecurity participantSecurity(dds_entity_t participant) {
  dds_guid_t own;
  checkDds(dds_get_guid(participant, &own), "dds_get_guid(participant)");
  // The local participant is in its own built-in topic from its creation on.
  const Entity reader(checkDds(dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr),
                               "dds_create_reader(DCPSParticipant)"));
  ParticipantSecurity security;
  constexpr int kBatch = 16;
  void* samples[kBatch] = {};
  dds_sample_info_t infos[kBatch];
  const dds_return_t n = checkDds(dds_read(reader.get(), samples, infos, kBatch, kBatch), "dds_read(DCPSParticipant)");
  for (dds_return_t i = 0; i < n; ++i) {
    const auto* entry = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
    if (!infos[i].valid_data || std::memcmp(&entry->key, &own, sizeof own) != 0) continue;
    security.identity_certificate = property(entry->qos, "dds.sec.auth.identity_certificate");
    security.governance = property(entry->qos, "dds.sec.access.governance");
    security.permissions = property(entry->qos, "dds.sec.access.permissions");
    security.secured = !security.identity_certificate.empty();
  }
  if (n > 0) dds_return_loan(reader.get(), samples, n);
  return security;
}

std::string describeParticipantSecurity(const ParticipantSecurity& security) {
  if (!security.secured)
    return "open (no DDS Security: any participant that reaches the domain may publish to it)";
  return "secured by DDS Security (identity " + security.identity_certificate + ", governance " +
         security.governance + ", permissions " + security.permissions + ")";
}

}  // namespace canyon
