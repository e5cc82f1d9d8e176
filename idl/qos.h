#pragma once
// QoS presets for canyon's topics (docs/dds.md explains each choice).
//
//   Sensor    IMU, pseudorange epochs, position fixes: RELIABLE + KEEP_ALL, bounded by max_samples;
//             a writer whose readers fall behind blocks up to max_blocking_time instead of
//             dropping, then write() fails with DDS_RETCODE_TIMEOUT. Volatile.
//   Stream    Estimate, FinalState, Residuals, Diagnostic: RELIABLE + KEEP_LAST stream_depth per
//             instance (vehicle, estimator), so a slow subscriber costs bounded memory and cannot
//             stall the estimators; it sees gaps in seq instead. Volatile.
//   Snapshot  SmoothedWindow: RELIABLE + KEEP_LAST snapshot_depth. Each sample supersedes the last.
//   Status    RELIABLE + TRANSIENT_LOCAL + KEEP_LAST status_depth (1): a subscriber joining late
//             gets the newest. A reader that must see every snapshot (the recorder) keeps more.
//   Control   ControlRequest, ControlReply, EpochAck: RELIABLE + KEEP_ALL, bounded. Volatile.
// Readers and writers of one topic use the same preset; RELIABLE and TRANSIENT_LOCAL must be
// offered by the writer and requested by the reader for them to take effect.
#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace canyon {

enum class QosProfile { Sensor, Stream, Snapshot, Status, Control };

std::string_view profileName(QosProfile profile);

struct QosOptions {
  // Sensor topics: history bound of each reader and writer (samples, all vehicles together).
  std::int32_t sensor_max_samples = 10000;
  // Control topics: history bound (requests, replies, acks are few).
  std::int32_t control_max_samples = 1000;
  // Output streams: samples kept per instance for a subscriber that is behind.
  std::int32_t stream_depth = 1000;
  // Smoothed-window snapshots kept per instance.
  std::int32_t snapshot_depth = 2;
  // Status snapshots kept per instance (vehicle, server). A writer keeps 1, so a late subscriber
  // gets only the newest; a reader that records every snapshot asks for more, or two snapshots
  // that arrive between two of its takes would leave only the second.
  std::int32_t status_depth = 1;
  // How long a RELIABLE writer may block in write() while readers are behind.
  std::chrono::milliseconds max_blocking_time{5000};
  // DDS partition ("" = the default partition). Readers and writers only match within one
  // partition: a way to split vehicles over servers, or to keep test runs apart.
  std::string partition;
};

// Owns a dds_qos_t. Move-only.
class Qos {
 public:
  Qos();  // all defaults (Cyclone's): what the presets start from
  ~Qos();
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;

  // Throws std::invalid_argument when an option is not positive.
  static Qos forProfile(QosProfile profile, const QosOptions& options = {});

  const dds_qos_t* get() const { return qos_; }
  dds_qos_t* get() { return qos_; }  // for dds_qset_* adjustments beyond the presets

 private:
  dds_qos_t* qos_;
};

}  // namespace canyon
