#pragma once
// Whether a participant runs with DDS Security, as Cyclone DDS itself reports it: the participant's
// own entry in the DCPSParticipant built-in topic carries the dds.sec.* properties its security
// plugins were loaded with (from the Cyclone config or the QoS). canyon-server says at start
// which way it runs (docs/reliability.md "Who may talk to the server").
#include <dds/dds.h>

#include <string>

namespace canyon {

struct ParticipantSecurity {
  bool secured = false;
  // The files the plugins were given (file:... URIs as in the config); empty when open.
  std::string identity_certificate, governance, permissions;
};

// Throws DdsError when the built-in topic cannot be read.
ParticipantSecurity participantSecurity(dds_entity_t participant);

// One line for a log: "secured by DDS Security (identity ..., governance ..., permissions ...)"
// or "open (no DDS Security: any participant that reaches the domain may publish to it)".
std::string describeParticipantSecurity(const ParticipantSecurity& security);

}  // namespace canyon
