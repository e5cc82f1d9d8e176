#include "clients/record/recorder.h"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <numeric>

#include "clients/record/wire_rows.h"
#include "idl/bounded_string.h"

namespace canyon {
namespace {

constexpr std::size_t kFramesKept = 64;        // estimate positions kept per (vehicle, estimator)
constexpr int kPollsBeforeFallback = 50;       // an LC residual waits this many polls for its estimate
constexpr std::size_t kMaxPending = 1000;      // then the oldest waiting residuals are resolved anyway
constexpr std::size_t kTakeBatch = 256;
// Status snapshots kept until taken: a server publishes one a second and on every control change,
// and the writer keeps only the newest, so a reader of depth 1 loses a snapshot whenever two
// arrive within one poll (up to 100 ms while it waits for estimates).
constexpr std::int32_t kStatusKept = 64;

QosOptions recordingStatusQos(QosOptions qos) {
  qos.status_depth = kStatusKept;
  return qos;
}

}  // namespace

Recorder::Recorder(const Participant& participant, RecorderOptions options, RecordingWriter& recording,
                   SqliteRecording* sqlite, CsvTableFile* smoothed, CsvTableFile* diagnostics, RowKeys keys)
    : options_(std::move(options)),
      recording_(recording),
      sqlite_(sqlite),
      smoothed_table_(smoothed),
      diagnostics_table_(diagnostics),
      keys_(std::move(keys)),
      estimates_(participant, options_.qos),
      finals_(participant, options_.qos),
      residuals_(participant, options_.qos),
      status_(participant, recordingStatusQos(options_.qos)) {
  if (options_.smoothed_window && smoothed_table_) smoothed_.emplace(participant, options_.qos);
  if (options_.diagnostics && diagnostics_table_) diagnostics_.emplace(participant, options_.qos);
}

bool Recorder::wanted(const char (&vehicle_id)[33]) const {
  return !options_.vehicle_id || boundedView(vehicle_id) == *options_.vehicle_id;
}

void Recorder::refuse(const char* topic, const std::exception& e) {
  if (counts_.refused++ < options_.max_logged_refusals)
    std::cerr << "canyon-record: refused a " << topic << " sample: " << e.what() << "\n";
}

template <typename Row>
void Recorder::store(const Row& row, std::uint64_t& counter) {
  if (!keys_.firstTime(row)) {
    ++counts_.duplicates;
    return;
  }
  recording_.write(row);
  if (sqlite_) sqlite_->write(row);
  ++counter;
}

void Recorder::handle(const canyon_v1_Estimate& s, const dds_sample_info_t& info) {
  estimate_loss_.observe(info.publication_handle, boundedView(s.vehicle_id), s.seq);
  RecordedEstimate row;
  try {
    row = estimateRow(s);
  } catch (const std::invalid_argument& e) {
    return refuse("Estimate", e);
  }
  const auto key = std::make_pair(row.vehicle_id, s.estimator);
  window_in_force_[key] = row.window;
  auto& frames = frames_[key];
  frames[row.time] = *row.geodetic;
  if (frames.size() > kFramesKept) frames.erase(frames.begin());
  newest_frame_[row.vehicle_id] = *row.geodetic;
  if (!options_.count_by || *options_.count_by == row.estimator) {
    auto [it, inserted] = newest_epoch_.try_emplace(row.vehicle_id, row.time);
    if (inserted || row.time > it->second) {
      it->second = row.time;
      ++epochs_;
    }
  }
  store(row, counts_.estimates);
}

void Recorder::handle(const canyon_v1_FinalState& s) {
  const auto it = window_in_force_.find({std::string(boundedView(s.vehicle_id)), s.estimator});
  try {
    store(finalStateRow(s, it == window_in_force_.end() ? std::nullopt : it->second), counts_.final_states);
  } catch (const std::invalid_argument& e) {
    refuse("FinalState", e);
  }
}

void Recorder::writeResidualRows(const canyon_v1_Residuals& s, const Geodetic& frame) {
  std::vector<RecordedResidual> rows;
  try {
    rows = residualRows(s, frame);
  } catch (const std::invalid_argument& e) {
    return refuse("Residuals", e);
  }
  for (const RecordedResidual& row : rows) store(row, counts_.residual_rows);
}

void Recorder::handle(const canyon_v1_Residuals& s) {
  if (!needsFrame(s)) return writeResidualRows(s, Geodetic{});
  PendingResidual pending{s, 0};
  pending.sample.satellites = {};  // not owned by the copy; LC samples carry no satellites
  pending_.push_back(pending);
}

void Recorder::resolvePending(bool at_finish) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    const canyon_v1_Residuals& s = it->sample;
    const std::string vehicle(boundedView(s.vehicle_id));
    const auto frames = frames_.find({vehicle, s.estimator});
    std::optional<Geodetic> frame;
    if (frames != frames_.end()) {
      if (auto f = frames->second.find(s.time_ns); f != frames->second.end()) frame = f->second;
    }
    const bool give_up = at_finish || ++it->polls_waited > kPollsBeforeFallback || pending_.size() > kMaxPending;
    if (!frame && give_up) {
      if (auto newest = newest_frame_.find(vehicle); newest != newest_frame_.end()) {
        frame = newest->second;
        ++counts_.approximate_frames;
      } else {
        refuse("Residuals", std::invalid_argument(fmt::format(
                                "LC residual at {} ns: no estimate of vehicle {} to rotate it to ECEF", s.time_ns,
                                vehicle)));
        it = pending_.erase(it);
        continue;
      }
    }
    if (!frame) {
      ++it;
      continue;
    }
    writeResidualRows(s, *frame);
    it = pending_.erase(it);
  }
}

void Recorder::handle(const canyon_v1_Status& s) {
  // A server that serves no vehicle yet says so with an empty vehicle id and no estimators: no row.
  if (boundedView(s.vehicle_id).empty() && s.estimators._length == 0) return;
  std::vector<RecordedStatus> rows;
  try {
    rows = statusRows(s);
  } catch (const std::invalid_argument& e) {
    return refuse("Status", e);
  }
  for (const RecordedStatus& row : rows) store(row, counts_.status_rows);
  // A recorder started after a vehicle's last estimate (restarted between streams) still labels
  // the final states the server publishes at its stop with the window in force: the Status
  // (TRANSIENT_LOCAL) tells it. An estimate seen is newer information and is kept.
  // statusRows gives one row per estimator, in the sample's order, with the window as rows carry it.
  for (std::size_t j = 0; j < rows.size(); ++j)
    window_in_force_.try_emplace({rows[j].vehicle_id, s.estimators._buffer[j].estimator}, rows[j].window);
}

bool Recorder::outputsMatched() const {
  return estimates_.matchedWriters() > 0 && finals_.matchedWriters() > 0 && residuals_.matchedWriters() > 0 &&
         status_.matchedWriters() > 0;
}

std::size_t Recorder::poll(std::chrono::milliseconds wait) {
  std::size_t taken = 0;
  // Estimates first: FinalState and LC residuals of an epoch need its estimate (window, frame).
  {
    auto batch = estimates_.take(kTakeBatch, wait);
    taken += batch.size();
    // A take returns the samples instance (vehicle, estimator) by instance; a writer numbers them
    // per vehicle across its estimators, so they are handled in publication order: with two
    // epochs in one batch, instance order would look like lost and reordered samples.
    std::vector<std::size_t> order(batch.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return std::make_pair(batch.info(a).publication_handle, batch[a].seq) <
             std::make_pair(batch.info(b).publication_handle, batch[b].seq);
    });
    for (std::size_t i : order)
      if (wanted(batch[i].vehicle_id)) handle(batch[i], batch.info(i));
  }
  {
    auto batch = finals_.take(kTakeBatch);
    taken += batch.size();
    for (const auto& s : batch)
      if (wanted(s.vehicle_id)) handle(s);
  }
  {
    auto batch = residuals_.take(kTakeBatch);
    taken += batch.size();
    for (const auto& s : batch)
      if (wanted(s.vehicle_id)) handle(s);
  }
  {
    auto batch = status_.take(kTakeBatch);
    taken += batch.size();
    for (const auto& s : batch)
      if (wanted(s.vehicle_id)) handle(s);
  }
  if (smoothed_) {
    auto batch = smoothed_->take(16);
    taken += batch.size();
    for (const auto& s : batch) {
      if (!wanted(s.vehicle_id)) continue;
      try {
        counts_.smoothed_rows += writeSmoothedWindow(*smoothed_table_, s);
      } catch (const std::invalid_argument& e) {
        refuse("SmoothedWindow", e);
      }
    }
  }
  if (diagnostics_) {
    auto batch = diagnostics_->take(kTakeBatch);
    taken += batch.size();
    for (const auto& s : batch) {
      if (!wanted(s.vehicle_id)) continue;
      writeDiagnostic(*diagnostics_table_, s);
      ++counts_.diagnostics;
    }
  }
  resolvePending(false);
  counts_.estimate_seq_gaps = estimate_loss_.lost();
  if (sqlite_) sqlite_->commit();
  return taken;
}

void Recorder::finish(int max_passes) {
  for (int pass = 0; pass < max_passes; ++pass)
    if (poll(std::chrono::milliseconds(0)) == 0) break;
  resolvePending(true);
  if (sqlite_) sqlite_->commit();
  recording_.flush();
}

}  // namespace canyon
