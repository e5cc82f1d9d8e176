#include "idl/qos.h"

#include <new>
#include <stdexcept>
#include <string>

namespace canyon {

namespace {

void requirePositive(std::int64_t value, const char* name) {
  if (value <= 0) {
    throw std::invalid_argument(std::string("QosOptions.") + name + " must be > 0, got " +
                                std::to_string(value));
  }
}

dds_duration_t toDuration(std::chrono::milliseconds ms) { return DDS_MSECS(ms.count()); }

void keepAllBounded(dds_qos_t* qos, std::int32_t max_samples) {
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  // Per instance as large as the total: one vehicle may use the whole budget.
  dds_qset_resource_limits(qos, max_samples, DDS_LENGTH_UNLIMITED, max_samples);
}

}  // namespace

std::string_view profileName(QosProfile profile) {
  switch (profile) {
    case QosProfile::Sensor: return "sensor";
    case QosProfile::Stream: return "stream";
    case QosProfile::Snapshot: return "snapshot";
    case QosProfile::Status: return "status";
    case QosProfile::Control: return "control";
  }
  return "unknown";
}

Qos::Qos() : qos_(dds_create_qos()) {
  if (qos_ == nullptr) throw std::bad_alloc();
}

Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}

Qos::Qos(Qos&& other) noexcept : qos_(other.qos_) { other.qos_ = nullptr; }

Qos& Qos::operator=(Qos&& other) noexcept {
  if (this != &other) {
    if (qos_ != nullptr) dds_delete_qos(qos_);
    qos_ = other.qos_;
    other.qos_ = nullptr;
  }
  return *this;
}

Qos Qos::forProfile(QosProfile profile, const QosOptions& options) {
  requirePositive(options.sensor_max_samples, "sensor_max_samples");
  requirePositive(options.control_max_samples, "control_max_samples");
  requirePositive(options.stream_depth, "stream_depth");
  requirePositive(options.snapshot_depth, "snapshot_depth");
  requirePositive(options.status_depth, "status_depth");
  requirePositive(options.max_blocking_time.count(), "max_blocking_time");

  Qos qos;
  dds_qos_t* q = qos.get();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, toDuration(options.max_blocking_time));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  if (!options.partition.empty()) dds_qset_partition1(q, options.partition.c_str());
  switch (profile) {
    case QosProfile::Sensor:
      keepAllBounded(q, options.sensor_max_samples);
      break;
    case QosProfile::Control:
      keepAllBounded(q, options.control_max_samples);
      break;
    case QosProfile::Stream:
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, options.stream_depth);
      break;
    case QosProfile::Snapshot:
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, options.snapshot_depth);
      break;
    case QosProfile::Status:
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, options.status_depth);
      break;
  }
  return qos;
}

}  // namespace canyon
