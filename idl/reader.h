#pragma once
// Reader<T>: subscribes to wire samples of type T on its topic with its QoS preset
// (TopicTraits<T>). take() hands out samples as a SampleBatch<T>, which frees their memory.
#include <dds/dds.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "idl/dds_error.h"
#include "idl/entity.h"
#include "idl/participant.h"
#include "idl/qos.h"
#include "idl/sample_batch.h"
#include "idl/topic.h"
#include "idl/wait_set.h"

namespace canyon {

template <class T>
class Reader {
 public:
  explicit Reader(const Participant& participant, const QosOptions& options = {})
      : Reader(participant, Qos::forProfile(TopicTraits<T>::profile, options)) {}
  Reader(const Participant& participant, const Qos& qos)
      : topic_(participant, topicQos<T>()),
        entity_(checkDds(dds_create_reader(participant.handle(), topic_.handle(), qos.get(), nullptr),
                         "dds_create_reader(" + topic_.name() + ")")),
        any_sample_(checkDds(dds_create_readcondition(entity_.get(), DDS_ANY_STATE),
                             "dds_create_readcondition(" + topic_.name() + ")")),
        waitset_(entity_.get()) {
    waitset_.attach(any_sample_.get());
  }

  // Takes (removes from the reader) up to max_samples samples that carry data. When there are
  // none, waits up to `timeout` for some; returns an empty batch if none came. Instance state
  // changes (a writer gone) are taken and dropped. Throws std::invalid_argument for
  // max_samples == 0, DdsError when a DDS call fails.
  SampleBatch<T> take(std::size_t max_samples = 256, std::chrono::nanoseconds timeout = {}) {
    if (max_samples == 0 || max_samples > std::numeric_limits<std::int32_t>::max()) {
      throw std::invalid_argument("Reader<" + topic_.name() + ">::take: max_samples must be in 1.." +
                                  std::to_string(std::numeric_limits<std::int32_t>::max()));
    }
    const dds_time_t deadline = deadlineAfter(timeout);
    SampleBatch<T> batch;
    while (true) {
      takeAvailable(batch, max_samples);
      if (!batch.empty() || dds_time() >= deadline) return batch;
      waitset_.waitUntil(deadline);
    }
  }

  bool waitForMatch(std::chrono::nanoseconds timeout, std::uint32_t min_writers = 1) const {
    return waitForSubscriptionMatch(entity_.get(), min_writers, timeout);
  }
  std::uint32_t matchedWriters() const { return canyon::matchedWriters(entity_.get()); }

  dds_entity_t handle() const { return entity_.get(); }
  const std::string& topicName() const { return topic_.name(); }

 private:
  // Slots handed to one dds_take. Taking in chunks keeps the cost of a take proportional to what
  // the reader holds, not to max_samples: every slot offered is zeroed before and freed after.
  static constexpr std::size_t kChunk = 64;

  // Appends to `batch` what the reader holds, up to max_samples in all, chunk by chunk until a
  // chunk comes back short.
  void takeAvailable(SampleBatch<T>& batch, std::size_t max_samples) {
    void* slots[kChunk];
    while (batch.size() < max_samples) {
      const std::size_t offered = std::min(kChunk, max_samples - batch.size());
      const std::size_t first = batch.extend(offered);
      for (std::size_t i = 0; i < offered; ++i) slots[i] = batch.slot(first + i);
      dds_return_t taken =
          dds_take(entity_.get(), slots, batch.infoSlots(first), offered, static_cast<std::uint32_t>(offered));
      if (taken < 0) taken = checkDds(taken, "dds_take(" + topic_.name() + ")");  // the text only on failure
      // Short: the reader is empty. (Dropped notifications do not make a chunk short.)
      const bool drained = static_cast<std::size_t>(taken) < offered;
      batch.keepValid(first, static_cast<std::size_t>(taken));
      if (drained) return;
    }
  }

  // Declaration order is destruction order reversed: waitset, condition, reader, topic.
  Topic<T> topic_;
  Entity entity_;
  Entity any_sample_;  // read condition: true while the reader holds any sample
  WaitSet waitset_;
};

}  // namespace canyon
