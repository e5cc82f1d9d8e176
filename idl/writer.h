#pragma once
// Writer<T>: publishes wire samples of type T on its topic with its QoS preset (TopicTraits<T>).
// Usage: create, waitForMatch() (volatile topics deliver nothing to readers not yet matched),
// write() each sample, waitForAcks() before destruction so nothing in flight is lost.
#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "idl/dds_error.h"
#include "idl/entity.h"
#include "idl/owned_sample.h"
#include "idl/participant.h"
#include "idl/qos.h"
#include "idl/topic.h"
#include "idl/wait_set.h"

namespace canyon {

template <class T>
class Writer {
 public:
  explicit Writer(const Participant& participant, const QosOptions& options = {})
      : Writer(participant, Qos::forProfile(TopicTraits<T>::profile, options)) {}
  Writer(const Participant& participant, const Qos& qos)
      : topic_(participant, topicQos<T>()),
        entity_(checkDds(dds_create_writer(participant.handle(), topic_.handle(), qos.get(), nullptr),
                         "dds_create_writer(" + topic_.name() + ")")) {}

  // Throws DdsError; with code() == DDS_RETCODE_TIMEOUT when reliable readers stayed behind for
  // longer than the QoS max_blocking_time (the sample was not sent; writing it again is safe).
  // The sample goes out at once, also while the process batches writes (idl/write_batching.h).
  void write(const T& sample) {
    writeDeferred(sample);
    flush();
  }
  void write(const OwnedSample<T>& sample) { write(*sample); }
  // While the process batches writes, the sample waits in the writer's packet until flush() (or
  // until the packet is full), so that many small samples share one datagram; otherwise the same
  // as write(). Errors as for write().
  void writeDeferred(const T& sample) {
    const dds_return_t rc = dds_write(entity_.get(), &sample);
    if (rc < 0) checkDds(rc, "dds_write(" + topic_.name() + ")");  // the text only on failure: no allocation per sample
  }
  // Sends what writeDeferred() left waiting (nothing to do when nothing waits).
  void flush() { dds_write_flush(entity_.get()); }

  bool waitForMatch(std::chrono::nanoseconds timeout, std::uint32_t min_readers = 1) const {
    return waitForPublicationMatch(entity_.get(), min_readers, timeout);
  }
  // True when every matched reliable reader acknowledged everything written; false on timeout.
  bool waitForAcks(std::chrono::nanoseconds timeout) const {
    const dds_duration_t wait = timeout.count() > 0 ? timeout.count() : 0;
    const dds_return_t rc = dds_wait_for_acks(entity_.get(), wait);
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    checkDds(rc, "dds_wait_for_acks(" + topic_.name() + ")");
    return true;
  }
  std::uint32_t matchedReaders() const { return canyon::matchedReaders(entity_.get()); }

  dds_entity_t handle() const { return entity_.get(); }
  const std::string& topicName() const { return topic_.name(); }

 private:
  Topic<T> topic_;  // declared first: destroyed after the writer that uses it
  Entity entity_;
};

}  // namespace canyon
