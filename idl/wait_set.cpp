#include "idl/wait_set.h"

#include <limits>

#include "idl/dds_error.h"

namespace canyon {

dds_time_t deadlineAfter(std::chrono::nanoseconds timeout) {
  const dds_time_t now = dds_time();
  const std::int64_t ns = timeout.count();
  if (ns <= 0) return now;
  if (ns >= DDS_NEVER - now) return DDS_NEVER;
  return now + ns;
}

WaitSet::WaitSet(dds_entity_t entity) {
  const dds_entity_t participant = checkDds(dds_get_participant(entity), "dds_get_participant");
  waitset_ = Entity(checkDds(dds_create_waitset(participant), "dds_create_waitset"));
}

void WaitSet::attach(dds_entity_t condition) {
  checkDds(dds_waitset_attach(waitset_.get(), condition, static_cast<dds_attach_t>(condition)),
           "dds_waitset_attach");
}

bool WaitSet::waitUntil(dds_time_t deadline) {
  return checkDds(dds_waitset_wait_until(waitset_.get(), nullptr, 0, deadline),
                  "dds_waitset_wait_until") > 0;
}

std::uint32_t matchedReaders(dds_entity_t writer) {
  dds_publication_matched_status_t status;
  checkDds(dds_get_publication_matched_status(writer, &status), "dds_get_publication_matched_status");
  return status.current_count;
}

std::uint32_t matchedWriters(dds_entity_t reader) {
  dds_subscription_matched_status_t status;
  checkDds(dds_get_subscription_matched_status(reader, &status),
           "dds_get_subscription_matched_status");
  return status.current_count;
}

namespace {

// Waits on the entity's status condition for `status_mask`, re-reading the count after every
// trigger (reading the status resets its trigger), until `enough()` or the deadline.
template <class Count>
bool waitForStatus(dds_entity_t entity, std::uint32_t status_mask, std::uint32_t wanted,
                   std::chrono::nanoseconds timeout, Count count) {
  const dds_time_t deadline = deadlineAfter(timeout);
  checkDds(dds_set_status_mask(entity, status_mask), "dds_set_status_mask");
  WaitSet waitset(entity);
  waitset.attach(entity);
  while (true) {
    if (count(entity) >= wanted) return true;
    if (dds_time() >= deadline) return false;
    waitset.waitUntil(deadline);
  }
}

}  // namespace

bool waitForPublicationMatch(dds_entity_t writer, std::uint32_t min_readers,
                             std::chrono::nanoseconds timeout) {
  return waitForStatus(writer, DDS_PUBLICATION_MATCHED_STATUS, min_readers, timeout, matchedReaders);
}

bool waitForSubscriptionMatch(dds_entity_t reader, std::uint32_t min_writers,
                              std::chrono::nanoseconds timeout) {
  return waitForStatus(reader, DDS_SUBSCRIPTION_MATCHED_STATUS, min_writers, timeout, matchedWriters);
}

}  // namespace canyon
