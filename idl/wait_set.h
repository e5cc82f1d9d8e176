#pragma once
// WaitSet: a DDS waitset (blocks a thread until an attached condition triggers), owned RAII, and
// the bounded waits built on it: waiting for matched readers/writers. Every wait has a deadline.
#include <dds/dds.h>

#include <chrono>
#include <cstdint>

#include "idl/entity.h"

namespace canyon {

// dds_time() + timeout, saturating to DDS_NEVER. Negative timeouts mean "now".
dds_time_t deadlineAfter(std::chrono::nanoseconds timeout);

class WaitSet {
 public:
  // Creates the waitset in the participant that owns `entity` (any reader/writer/participant).
  explicit WaitSet(dds_entity_t entity);
  // Attaches a condition: a reader/read condition (data) or an entity's status condition.
  void attach(dds_entity_t condition);
  // Blocks until an attached condition triggers or `deadline` passes. Returns true if triggered.
  bool waitUntil(dds_time_t deadline);

 private:
  Entity waitset_;
};

// Blocks until `writer` matches at least `min_readers` readers, or the timeout passes. Returns
// whether it did. Samples written before a match are not delivered to that reader (volatile).
bool waitForPublicationMatch(dds_entity_t writer, std::uint32_t min_readers,
                             std::chrono::nanoseconds timeout);
// Same for a reader and its matched writers.
bool waitForSubscriptionMatch(dds_entity_t reader, std::uint32_t min_writers,
                              std::chrono::nanoseconds timeout);

std::uint32_t matchedReaders(dds_entity_t writer);
std::uint32_t matchedWriters(dds_entity_t reader);

}  // namespace canyon
