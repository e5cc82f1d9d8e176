#include "clients/xcdr1-bridge/relay.h"

#include "idl/dds_error.h"

namespace canyon {

namespace {
constexpr int kBatch = 64;
}

Relay::Relay(dds_entity_t from_participant, const dds_topic_descriptor_t& from_type, const Qos& reader_qos,
             dds_entity_t to_participant, const dds_topic_descriptor_t& to_type, const Qos& writer_qos,
             const char* topic_name, QosProfile profile)
    : name_(topic_name) {
  const Qos topic_qos = Qos::forProfile(profile);
  const dds_entity_t from_topic =
      checkDds(dds_create_topic(from_participant, &from_type, topic_name, topic_qos.get(), nullptr),
               "dds_create_topic(" + name_ + ")");
  const dds_entity_t to_topic = checkDds(
      dds_create_topic(to_participant, &to_type, topic_name, topic_qos.get(), nullptr), "dds_create_topic(" + name_ + ")");
  reader_ = checkDds(dds_create_reader(from_participant, from_topic, reader_qos.get(), nullptr),
                     "dds_create_reader(" + name_ + ")");
  writer_ = checkDds(dds_create_writer(to_participant, to_topic, writer_qos.get(), nullptr),
                     "dds_create_writer(" + name_ + ")");
  checkDds(dds_get_instance_handle(writer_, &writer_handle_), "dds_get_instance_handle(" + name_ + ")");
}

Relay::Relay(Relay&& other) noexcept
    : name_(std::move(other.name_)),
      reader_(other.reader_),
      writer_(other.writer_),
      writer_handle_(other.writer_handle_),
      relayed_(other.relayed_),
      retries_(other.retries_) {
  other.reader_ = other.writer_ = 0;
}

Relay::~Relay() {
  if (writer_) dds_delete(writer_);
  if (reader_) dds_delete(reader_);
}

std::size_t Relay::pump(const std::vector<dds_instance_handle_t>& own_writers, const std::atomic<int>& stop) {
  std::size_t n = 0;
  while (true) {
    void* samples[kBatch] = {nullptr};
    dds_sample_info_t infos[kBatch];
    const dds_return_t taken = checkDds(dds_take(reader_, samples, infos, kBatch, kBatch), "dds_take(" + name_ + ")");
    if (taken <= 0) break;
    for (dds_return_t i = 0; i < taken; ++i) {
      if (!infos[i].valid_data) continue;
      bool own = false;
      for (dds_instance_handle_t h : own_writers) own = own || infos[i].publication_handle == h;
      if (own) continue;
      // A full KEEP_ALL reader on the far side makes the write time out: back-pressure, so the
      // sample is written again (the reader here then fills, and so does the peer's writer).
      dds_return_t rc;
      while ((rc = dds_write(writer_, samples[i])) == DDS_RETCODE_TIMEOUT && stop.load() == 0) ++retries_;
      if (rc == DDS_RETCODE_TIMEOUT) break;  // stopping: the far side took nothing
      if (rc != DDS_RETCODE_OK) {
        dds_return_loan(reader_, samples, taken);
        checkDds(rc, "dds_write(" + name_ + ")");
      }
      ++n;
    }
    dds_return_loan(reader_, samples, taken);
    if (taken < kBatch || stop.load() != 0) break;
  }
  relayed_ += n;
  return n;
}

}  // namespace canyon
