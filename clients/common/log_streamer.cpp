#include "clients/common/log_streamer.h"

#include <cmath>
#include <stdexcept>
#include <thread>

#include "idl/conversions/measurements.h"
#include "idl/write_batching.h"

namespace canyon {
namespace {

using Clock = std::chrono::steady_clock;

// Real-time pacing writes a record up to this much before its due time (see streamFrom).
constexpr std::chrono::milliseconds kPacingSlack{1};

bool isEpochRecord(const LogRecord& r) {
  const RecordKind k = recordKind(r);
  return k == RecordKind::Gnss || k == RecordKind::Fix;
}

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace

std::size_t epochStartIndex(const std::vector<LogRecord>& records, std::size_t k) {
  if (k == 0) return 0;
  std::size_t seen = 0;  // epochs begun so far
  std::optional<GpsNanos> current;
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!isEpochRecord(records[i])) continue;
    const GpsNanos t = recordTime(records[i]);
    if (current && t == *current) continue;
    if (seen == k) {
      // records[i] begins epoch k: start after the last epoch record before it.
      std::size_t j = i;
      while (j > 0 && !isEpochRecord(records[j - 1])) --j;
      return j;
    }
    current = t;
    ++seen;
  }
  return records.size();
}

std::size_t firstEpochAfter(const std::vector<LogRecord>& records, GpsNanos time) {
  std::size_t index = 0;
  std::optional<GpsNanos> current;
  for (const LogRecord& record : records) {
    if (!isEpochRecord(record)) continue;
    const GpsNanos t = recordTime(record);
    if (current && t == *current) continue;
    if (t > time) return index;
    current = t;
    ++index;
  }
  return index;
}

std::size_t countEpochs(const std::vector<LogRecord>& records, std::size_t first) {
  std::size_t n = 0;
  std::optional<GpsNanos> current;
  for (std::size_t i = first; i < records.size(); ++i) {
    if (!isEpochRecord(records[i])) continue;
    const GpsNanos t = recordTime(records[i]);
    if (current && t == *current) continue;
    current = t;
    ++n;
  }
  return n;
}

LogStreamer::LogStreamer(const Participant& participant, const QosOptions& qos, StreamOptions options)
    : options_(std::move(options)),
      imu_writer_(participant, qos),
      epoch_writer_(participant, qos),
      fix_writer_(participant, qos),
      odometry_writer_(participant, qos),
      ack_reader_(participant, qos),
      acks_(options_.vehicle_id) {
  if (options_.vehicle_id.empty() || options_.vehicle_id.size() > 32)
    throw std::invalid_argument("vehicle id must have 1 to 32 characters");
  if (options_.pacing == Pacing::RealTimeMultiple && !(std::isfinite(options_.rate) && options_.rate > 0))
    throw std::invalid_argument("rate must be a positive number");
  if (options_.max_in_flight < 1) throw std::invalid_argument("max_in_flight must be at least 1");
}

bool LogStreamer::waitForServer() {
  const auto t = options_.match_timeout;
  return imu_writer_.waitForMatch(t) && epoch_writer_.waitForMatch(t) && fix_writer_.waitForMatch(t) &&
         ack_reader_.waitForMatch(t);
}

void LogStreamer::takeAcks(std::chrono::nanoseconds wait) {
  if (batch_imu_) imu_writer_.flush();
  const SampleBatch<canyon_v1_EpochAck> batch = ack_reader_.take(256, wait);
  for (const canyon_v1_EpochAck& ack : batch) acks_.acknowledged(ack);
}

bool LogStreamer::waitForAllAcks(std::chrono::nanoseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  takeAcks(std::chrono::nanoseconds(0));
  while (acks_.outstanding() > 0 && Clock::now() < deadline)
    takeAcks(std::min<std::chrono::nanoseconds>(std::chrono::milliseconds(100), deadline - Clock::now()));
  return acks_.outstanding() == 0;
}

template <class W, class S>
bool LogStreamer::writeWithRetry(W& writer, const S& sample, StreamReport& report, bool deferred) {
  const auto deadline = Clock::now() + options_.ack_timeout;
  while (true) {
    try {
      if (deferred) {
        writer.writeDeferred(*sample);
      } else {
        writer.write(sample);
      }
      return true;
    } catch (const DdsError& e) {
      // The server's KEEP_ALL reader was full for max_blocking_time: it is behind, not gone.
      if (e.code() != DDS_RETCODE_TIMEOUT) throw;
      ++report.write_retries;
      if (Clock::now() >= deadline) {
        report.error = writer.topicName() + ": the server took nothing for " +
                       std::to_string(options_.ack_timeout.count()) + " ms";
        return false;
      }
      takeAcks(std::chrono::nanoseconds(0));
    }
  }
}

StreamReport LogStreamer::stream(const std::vector<LogRecord>& records, const ProgressCallback& progress,
                                 const EpochHook& before_epoch, const std::atomic<bool>* stop) {
  std::size_t i = epochStartIndex(records, options_.start_epoch);
  const std::size_t total = countEpochs(records, i);
  // Only real-time or unpaced streams batch: flow control already bounds what is in flight by
  // acknowledgements, and the rates are where the datagrams cost.
  const bool batch = options_.pacing != Pacing::FlowControlled;
  std::optional<WriteBatching> batching;
  if (batch) batching.emplace();
  batch_imu_ = batch;
  StreamReport report = streamFrom(
      [&]() -> const LogRecord* { return i < records.size() ? &records[i++] : nullptr; }, total, progress,
      before_epoch, stop);
  imu_writer_.flush();
  batch_imu_ = false;
  return report;
}

StreamReport LogStreamer::streamLive(LogReader& reader, const ProgressCallback& progress,
                                     const std::atomic<bool>* stop) {
  std::optional<LogRecord> current;
  return streamFrom(
      [&]() -> const LogRecord* {
        current = reader.next();
        return current ? &*current : nullptr;
      },
      0, progress, {}, stop);
}

StreamReport LogStreamer::streamFrom(const std::function<const LogRecord*()>& next, std::size_t epochs_total,
                                     const ProgressCallback& progress, const EpochHook& before_epoch,
                                     const std::atomic<bool>* stop) {
  StreamReport report;
  const Clock::time_point start = Clock::now();
  StreamProgress p;
  p.epochs_total = epochs_total;
  std::optional<GpsNanos> t0, current_epoch;
  std::size_t imu_since_poll = 0;

  while (report.error.empty()) {
    if (stop && stop->load()) {
      report.interrupted = true;
      break;
    }
    const LogRecord* next_record = next();
    if (!next_record) break;
    const LogRecord& record = *next_record;
    if (recordKind(record) == RecordKind::Truth) continue;
    const GpsNanos t = recordTime(record);
    if (!t0) t0 = t;
    const bool epoch_record = isEpochRecord(record);
    if (epoch_record && (!current_epoch || t != *current_epoch)) {
      if (current_epoch) {
        ++p.epochs_sent;
        if (progress) {
          p.data_seconds = secondsBetween(*t0, *current_epoch);
          p.wall_seconds = secondsSince(start);
          progress(p);
        }
      }
      current_epoch = t;
      if (batch_imu_) imu_writer_.flush();  // the hook may wait for the server to have it all
      if (before_epoch) before_epoch(p.epochs_sent);
    }

    if (options_.pacing == Pacing::RealTimeMultiple) {
      const auto due = start + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(secondsBetween(*t0, t) / options_.rate));
      // Sleep by waiting for acks, so that the server's ack writer is never held up. What is due
      // within kPacingSlack goes out now: a fast IMU then costs one wait per burst, not per sample.
      while (Clock::now() < due - kPacingSlack)
        takeAcks(std::min<Clock::duration>(due - Clock::now(), std::chrono::milliseconds(50)));
    }
    if (options_.pacing == Pacing::FlowControlled && epoch_record) {
      const auto deadline = Clock::now() + options_.ack_timeout;
      while (acks_.outstanding() >= options_.max_in_flight && Clock::now() < deadline)
        takeAcks(std::chrono::milliseconds(100));
      if (acks_.outstanding() >= options_.max_in_flight) {
        report.error = "no acknowledgement from the server for " + std::to_string(options_.ack_timeout.count()) +
                       " ms (" + std::to_string(acks_.outstanding()) + " epochs outstanding)";
        break;
      }
    }

    if (batch_imu_ && !std::holds_alternative<ImuSample>(record)) imu_writer_.flush();  // the IMU before it goes first
    if (const auto* imu = std::get_if<ImuSample>(&record)) {
      if (!writeWithRetry(imu_writer_, toWire(*imu, options_.vehicle_id, imu_seq_), report, batch_imu_)) break;
      ++imu_seq_;
      ++report.imu_sent;
      if (++imu_since_poll >= 256) {
        takeAcks(std::chrono::nanoseconds(0));
        imu_since_poll = 0;
      }
    } else if (const auto* odometry = std::get_if<OdometrySample>(&record)) {
      if (!odometry_matched_ && !(odometry_matched_ = odometry_writer_.waitForMatch(options_.match_timeout))) {
        report.error = "no reader of the odometry topic appeared within " +
                       std::to_string(options_.match_timeout.count()) + " ms (a server without odometry input?)";
        break;
      }
      if (!writeWithRetry(odometry_writer_, toWire(*odometry, options_.vehicle_id, odometry_seq_), report)) break;
      ++odometry_seq_;
      ++report.odometry_sent;
    } else if (const auto* epoch = std::get_if<PseudorangeEpoch>(&record)) {
      if (!writeWithRetry(epoch_writer_, toWire(*epoch, options_.vehicle_id, epoch_seq_), report)) break;
      acks_.sent(canyon_v1_SOURCE_PSEUDORANGE_EPOCH, epoch_seq_++, epoch->time);
      ++report.pseudorange_epochs_sent;
      takeAcks(std::chrono::nanoseconds(0));
    } else if (const auto* fix = std::get_if<PositionFix>(&record)) {
      if (!writeWithRetry(fix_writer_, toWire(*fix, options_.vehicle_id, fix_seq_), report)) break;
      acks_.sent(canyon_v1_SOURCE_POSITION_FIX, fix_seq_++, fix->time);
      ++report.fixes_sent;
      takeAcks(std::chrono::nanoseconds(0));
    }
    report.data_seconds = secondsBetween(*t0, t);
  }
  if (current_epoch && report.error.empty() && !report.interrupted) ++p.epochs_sent;
  report.epochs_sent = p.epochs_sent;
  report.send_seconds = secondsSince(start);

  if (report.error.empty() && !report.interrupted) {
    report.all_acknowledged = waitForAllAcks(options_.ack_timeout);
    if (!report.all_acknowledged)
      report.error = std::to_string(acks_.outstanding()) + " GNSS samples not acknowledged within " +
                     std::to_string(options_.ack_timeout.count()) + " ms";
  }
  // Whatever happened, what was written must reach the server before the writers go.
  imu_writer_.waitForAcks(options_.ack_timeout);
  epoch_writer_.waitForAcks(options_.ack_timeout);
  fix_writer_.waitForAcks(options_.ack_timeout);
  odometry_writer_.waitForAcks(options_.ack_timeout);
  report.acknowledged = acks_.acknowledgedCount();
  report.unused = acks_.unusedCount();
  report.wall_seconds = secondsSince(start);
  if (progress) {
    p.data_seconds = report.data_seconds;
    p.wall_seconds = report.wall_seconds;
    progress(p);
  }
  return report;
}

}  // namespace canyon
