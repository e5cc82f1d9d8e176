#pragma once
// LogStreamer: publishes the records of a canonical log (IMU samples, pseudorange epochs, position
// fixes, odometry samples; ground truth is not sent) as one vehicle, in log order, on the server's input topics.
// Pacing:
//   FlowControlled     as fast as the server takes it: at most max_in_flight GNSS samples are
//                      sent and not yet acknowledged (EpochAck); nothing is ever dropped.
//   RealTimeMultiple   at `rate` x the log's own time (50 = fifty times real time); a record
//                      goes out up to 1 ms before its time, so that a fast IMU is written in bursts.
//   AsFastAsPossible   no pacing; the sensor topics' KEEP_ALL back-pressure is the only brake.
// In every mode a write the server's full reader refused (DDS timeout) is retried, the acks are
// taken as they come, and the end waits (bounded by ack_timeout) for the ack of every GNSS sample
// sent. Seq numbers start at 0 per topic for each LogStreamer.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "clients/common/ack_tracker.h"
#include "idl/dds.h"
#include "solver/log/log_reader.h"
#include "solver/log/log_record.h"

namespace canyon {

enum class Pacing { FlowControlled, RealTimeMultiple, AsFastAsPossible };

struct StreamOptions {
  std::string vehicle_id;                        // required, at most 32 characters
  Pacing pacing = Pacing::FlowControlled;
  double rate = 1.0;                             // RealTimeMultiple: x real time, > 0
  std::size_t max_in_flight = 8;                 // FlowControlled: unacknowledged GNSS samples, >= 1
  std::size_t start_epoch = 0;                   // resume at this GNSS epoch (0-based, see epochStartIndex)
  std::chrono::milliseconds match_timeout{10000};  // for the server's readers to appear
  std::chrono::milliseconds ack_timeout{30000};    // longest wait for an ack (flow control and at the end)
};

struct StreamProgress {
  std::size_t epochs_sent = 0;   // GNSS epochs (distinct times of GNSS/FIX records) sent so far
  std::size_t epochs_total = 0;  // in the part of the log being sent
  double data_seconds = 0;       // log time covered so far
  double wall_seconds = 0;       // since streaming began
};

struct StreamReport {
  std::uint64_t imu_sent = 0;
  std::uint64_t pseudorange_epochs_sent = 0;
  std::uint64_t fixes_sent = 0;
  std::uint64_t odometry_sent = 0;
  std::uint64_t acknowledged = 0;
  std::uint64_t unused = 0;           // acknowledged, but rejected or used by no estimator
  std::uint64_t write_retries = 0;    // writes repeated after the server's reader was full
  std::size_t epochs_sent = 0;
  bool all_acknowledged = false;
  bool interrupted = false;
  double wall_seconds = 0;            // the whole stream, the final wait for acknowledgements included
  double send_seconds = 0;            // until the last record was written
  double data_seconds = 0;
  std::string error;                  // why streaming stopped early (empty when it did not)
};

// Index of the first record to send when resuming at GNSS epoch k: just after the last GNSS/FIX
// record of epoch k-1 (so the IMU between k-1 and k goes out first). records.size() when the log
// has no epoch k; 0 for k = 0.
std::size_t epochStartIndex(const std::vector<LogRecord>& records, std::size_t k);
// 0-based index of the first GNSS epoch later than `time` (countEpochs(records) when none is).
std::size_t firstEpochAfter(const std::vector<LogRecord>& records, GpsNanos time);
// Number of GNSS epochs (distinct times of GNSS and FIX records) in records[first, end).
std::size_t countEpochs(const std::vector<LogRecord>& records, std::size_t first = 0);

class LogStreamer {
 public:
  using ProgressCallback = std::function<void(const StreamProgress&)>;
  // Called before the GNSS epoch with this 0-based index (counted from start_epoch) is sent.
  using EpochHook = std::function<void(std::size_t epoch_index)>;

  // Creates the writers and the ack reader. Throws std::invalid_argument for bad options and
  // DdsError when DDS fails.
  LogStreamer(const Participant& participant, const QosOptions& qos, StreamOptions options);

  // Waits for the server's readers (and its ack writer). False on timeout.
  bool waitForServer();

  // Streams records[epochStartIndex(start_epoch) ..]. `stop` (may be null) ends it early.
  StreamReport stream(const std::vector<LogRecord>& records, const ProgressCallback& progress = {},
                      const EpochHook& before_epoch = {}, const std::atomic<bool>* stop = nullptr);

  // Streams the records of `reader` as they arrive (a pipe from a receiver adapter, e.g.
  // canyon-ubx2log --stream), each at once: the pace is the data's. start_epoch is not used.
  StreamReport streamLive(LogReader& reader, const ProgressCallback& progress = {},
                          const std::atomic<bool>* stop = nullptr);

  // Takes acks until none is outstanding or the timeout passes. True when none is.
  bool waitForAllAcks(std::chrono::nanoseconds timeout);
  const AckTracker& acks() const { return acks_; }

 private:
  // The loop of stream() and streamLive(): `next` gives the records, nullptr at the end.
  StreamReport streamFrom(const std::function<const LogRecord*()>& next, std::size_t epochs_total,
                          const ProgressCallback& progress, const EpochHook& before_epoch,
                          const std::atomic<bool>* stop);
  // deferred: Writer::writeDeferred (batched IMU), else Writer::write.
  template <class W, class S>
  bool writeWithRetry(W& writer, const S& sample, StreamReport& report, bool deferred = false);
  // Sends the IMU samples written deferred first, so none waits while the streamer does.
  void takeAcks(std::chrono::nanoseconds wait);

  StreamOptions options_;
  Writer<canyon_v1_ImuSample> imu_writer_;
  Writer<canyon_v1_PseudorangeEpoch> epoch_writer_;
  Writer<canyon_v1_PositionFix> fix_writer_;
  // Matched only when the first odometry sample goes out: a log without odometry does not need a
  // server that reads it.
  Writer<canyon_v1_OdometrySample> odometry_writer_;
  bool odometry_matched_ = false;
  Reader<canyon_v1_EpochAck> ack_reader_;
  AckTracker acks_;
  std::uint64_t imu_seq_ = 0, epoch_seq_ = 0, fix_seq_ = 0, odometry_seq_ = 0;
  // stream() paced in real time or not at all batches IMU samples into shared datagrams
  // (idl/write_batching.h), flushed before every other record and every wait; flow control and
  // streamLive() (the pace is the data's) send each sample at once.
  bool batch_imu_ = false;
};

}  // namespace canyon
