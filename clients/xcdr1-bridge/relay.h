#pragma once
// Relay: takes the samples of one topic on one participant and writes them on another, where the
// same topic has a type of the same C layout but another extensibility (canyon's @appendable type
// on one side, its @final XCDR1 twin on the other). The sample's memory is written as it was
// taken; only the serialisation differs. Samples the bridge itself wrote are not relayed back.
#include <dds/dds.h>

#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

#include "idl/qos.h"

namespace canyon {

class Relay {
 public:
  // The reader gets reader_qos, the writer writer_qos; the topics the preset's default.
  Relay(dds_entity_t from_participant, const dds_topic_descriptor_t& from_type, const Qos& reader_qos,
        dds_entity_t to_participant, const dds_topic_descriptor_t& to_type, const Qos& writer_qos,
        const char* topic_name, QosProfile profile);
  Relay(Relay&& other) noexcept;
  Relay(const Relay&) = delete;
  Relay& operator=(const Relay&) = delete;
  Relay& operator=(Relay&&) = delete;
  ~Relay();

  // Relays what the reader holds; returns how many samples went across. A write that times out is
  // repeated until `stop` is set.
  std::size_t pump(const std::vector<dds_instance_handle_t>& own_writers, const std::atomic<int>& stop);

  dds_instance_handle_t writerHandle() const { return writer_handle_; }
  const std::string& name() const { return name_; }
  std::size_t relayed() const { return relayed_; }
  std::size_t retries() const { return retries_; }  // writes repeated after a timeout

 private:
  std::string name_;
  dds_entity_t reader_ = 0, writer_ = 0;
  dds_instance_handle_t writer_handle_ = 0;
  std::size_t relayed_ = 0;
  std::size_t retries_ = 0;
};

}  // namespace canyon
