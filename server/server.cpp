#include "server/server.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "idl/bounded_string.h"
#include "idl/codes.h"
#include "idl/conversions/diagnostic.h"
#include "idl/conversions/measurements.h"
#include "idl/conversions/refusal_code.h"
#include "idl/conversions/window.h"
#include "idl/participant_security.h"
#include "server/control_wire.h"
#include "server/estimator_codes.h"
#include "server/memory_usage.h"
#include "server/wire_outputs.h"

namespace canyon {
namespace {

// Samples taken from a reader per pass; more wait for the next pass (bounded work per pass keeps
// control requests and status timely under load).
constexpr std::size_t kImuBatch = 2048;
constexpr std::size_t kEpochBatch = 64;
constexpr std::size_t kControlBatch = 64;
// A reader that stays full must not stall the server: acks and replies give up after this.
constexpr std::chrono::milliseconds kControlWriteBlocking{1000};

QosOptions qosFor(const ServerOptions& o) {
  QosOptions q;
  q.partition = o.partition;
  return q;
}

QosOptions controlWriterQos(const ServerOptions& o) {
  QosOptions q = qosFor(o);
  q.max_blocking_time = kControlWriteBlocking;
  return q;
}

std::string defaultServerId() {
  char host[64] = {0};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  std::string id = fmt::format("canyon-server-{}-{}", host, ::getpid());
  if (id.size() > 64) id = fmt::format("canyon-server-{}", ::getpid());
  return id;
}

}  // namespace

struct Server::Vehicle {
  explicit Vehicle(const std::string& id, SessionOptions options) : session(id, std::move(options)) {}
  VehicleSession session;
  TopicCounts imu, epochs, fixes, odometry;
  std::uint64_t estimate_seq = 0, window_seq = 0, final_seq = 0, residuals_seq = 0;
  std::uint64_t diagnostic_seq = 0, status_seq = 0, ack_seq = 0, reply_seq = 0;
};

Server::Server(ServerOptions options)
    : options_(std::move(options)),
      server_id_(options_.server_id.empty() ? defaultServerId() : options_.server_id),
      started_(Clock::now()),
      next_status_(started_),
      participant_(static_cast<dds_domainid_t>(options_.domain)),
      imu_reader_(participant_, qosFor(options_)),
      epoch_reader_(participant_, qosFor(options_)),
      fix_reader_(participant_, qosFor(options_)),
      odometry_reader_(participant_, qosFor(options_)),
      control_reader_(participant_, qosFor(options_)),
      estimate_writer_(participant_, qosFor(options_)),
      window_writer_(participant_, qosFor(options_)),
      final_writer_(participant_, qosFor(options_)),
      residuals_writer_(participant_, qosFor(options_)),
      diagnostic_writer_(participant_, qosFor(options_)),
      status_writer_(participant_, qosFor(options_)),
      ack_writer_(participant_, controlWriterQos(options_)),
      reply_writer_(participant_, controlWriterQos(options_)),
      waitset_(participant_.handle()) {
  options_.validate();
  if (!options_.journal.path.empty()) {
    journal_ = std::make_unique<Journal>(options_.journal);
    rebuildFromJournal();
  }
  for (dds_entity_t reader : {imu_reader_.handle(), epoch_reader_.handle(), fix_reader_.handle(),
                              odometry_reader_.handle(), control_reader_.handle()}) {
    conditions_.emplace_back(checkDds(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition"));
    waitset_.attach(conditions_.back().get());
  }
}

Server::~Server() = default;

void Server::run(const std::atomic<bool>& stop) {
  spdlog::info("serving on DDS domain {}{} as '{}'", options_.domain,
               options_.partition.empty() ? std::string() : ", partition '" + options_.partition + "'", server_id_);
  spdlog::info("DDS: {}", describeParticipantSecurity(participantSecurity(participant_.handle())));
  while (!stop.load()) {
    waitset_.waitUntil(waitDeadline(Clock::now()));
    pump(false);
  }
  shutdown();
}

dds_time_t Server::waitDeadline(Clock::time_point now) const {
  Clock::time_point until = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.idle_wait_s));
  until = std::min(until, next_status_);
  for (const auto& [id, v] : vehicles_)
    if (const auto expiry = v->session.nextHoldExpiry()) until = std::min(until, *expiry);
  const auto wait = std::max(Clock::duration::zero(), until - now);
  return dds_time() + std::chrono::duration_cast<std::chrono::nanoseconds>(wait).count();
}

void Server::pump(bool flush) {
  const Clock::time_point now = Clock::now();
  const bool imu_drained = takeImu(now);
  const bool epochs_drained = takePseudoranges(now);
  const bool fixes_drained = takeFixes(now);
  const bool odometry_drained = takeOdometry(now);
  // A hold may only expire once everything that arrived has been looked at: the IMU sample the
  // epoch waits for may be sitting in a reader.
  stepVehicles(now, imu_drained && epochs_drained && fixes_drained && odometry_drained, flush);
  takeControl();
  publishStatusIfDue(Clock::now(), false);
}

Server::Vehicle* Server::vehicleFor(const std::string& id, const char* topic, const WireHeader& header) {
  if (id.empty()) return nullptr;  // fromWire rejects it with its own diagnostic
  if (auto it = vehicles_.find(id); it != vehicles_.end()) return it->second.get();
  if (vehicles_.size() >= options_.max_vehicles) {
    diagnose(nullptr, topic, header, canyon_v1_DIAGNOSTIC_LIMIT_REACHED,
             fmt::format("vehicle '{}' not served: this server already serves {} vehicles (max_vehicles)", id,
                         options_.max_vehicles));
    return nullptr;
  }
  Vehicle& v = openSession(id);
  if (journal_) v.session.journalTo(journal_.get());
  spdlog::info("vehicle '{}': new session ({} of at most {})", id, vehicles_.size(), options_.max_vehicles);
  return &v;
}

Server::Vehicle& Server::openSession(const std::string& id) {
  SessionOptions so;
  so.estimators = options_.estimators;
  so.estimator = options_.estimator;
  so.window = options_.window;
  so.alignment = options_.alignment;
  so.latency_samples = options_.latency_samples;
  auto [it, inserted] = vehicles_.emplace(id, std::make_unique<Vehicle>(id, std::move(so)));
  return *it->second;
}

void Server::rebuildFromJournal() {
  for (const std::string& id : journal_->vehicles()) {
    if (vehicles_.size() >= options_.max_vehicles) {
      spdlog::error("journal {}: vehicle '{}' not rebuilt: this server serves at most {} vehicles (max_vehicles)",
                    options_.journal.path, id, options_.max_vehicles);
      continue;
    }
    const JournalContents contents = journal_->read(id);
    Vehicle& v = openSession(id);
    for (const std::string& issue : contents.issues) {
      spdlog::error("journal {}: vehicle '{}': {}", options_.journal.path, id, issue);
      diagnose(&v, "journal", WireHeader{id, 0, 0}, canyon_v1_DIAGNOSTIC_INVALID_VALUE, issue);
    }
    std::size_t published_through = 0;  // entries before this index had their outputs published
    for (std::size_t i = 0; i < contents.entries.size(); ++i)
      if (std::holds_alternative<PublishedMark>(contents.entries[i])) published_through = i + 1;
    restoreCounts(v, contents, published_through);
    std::size_t republished = 0;
    for (std::size_t i = 0; i < contents.entries.size(); ++i) {
      const SessionStep step = v.session.replay(contents.entries[i]);
      std::vector<RetiredWindow> retired = v.session.takeRetired();
      if (i < published_through) continue;
      ++republished;
      publish(v, step);
      publishRetired(v, retired);
    }
    v.session.journalTo(journal_.get());
    spdlog::info("vehicle '{}': rebuilt from {} journal entries (newest epoch {:.3f} s), {} of them not published "
                 "before the restart and published now",
                 id, contents.entries.size(), toSeconds(v.session.newestEpochTime()), republished);
  }
}

void Server::restoreCounts(Vehicle& v, const JournalContents& contents, std::size_t published_through) {
  // Rejections of entries after the mark are counted again as they are republished.
  if (published_through > 0)
    if (const auto& tally = std::get<PublishedMark>(contents.entries[published_through - 1]).tally) {
      auto restore = [](TopicCounts& c, const TopicTally& t) {
        c.rejected = t.rejected;
        c.unjournaled = t.unjournaled;
        c.lost_before = t.lost;
        c.received_before = t.unjournaled;  // the journaled samples are added below
      };
      restore(v.imu, tally->imu);
      restore(v.epochs, tally->epochs);
      restore(v.fixes, tally->fixes);
      restore(v.odometry, tally->odometry);
    }
  for (const JournalEntry& entry : contents.entries) {
    if (std::holds_alternative<SequencedImu>(entry)) ++v.imu.received_before;
    if (std::holds_alternative<SequencedOdometry>(entry)) ++v.odometry.received_before;
    if (const auto* epoch = std::get_if<GnssEpoch>(&entry))
      ++(epoch->source() == GnssSource::Pseudoranges ? v.epochs : v.fixes).received_before;
  }
}

void Server::commitJournal() {
  if (journal_) journal_->commit();
}

void Server::markPublished(const Vehicle& v) {
  if (!journal_) return;
  auto tally = [](const TopicCounts& c) { return TopicTally{c.rejected, c.lost(), c.unjournaled}; };
  journal_->markPublished(v.session.id(), InputTally{tally(v.imu), tally(v.epochs), tally(v.fixes), tally(v.odometry)});
  journal_->commit();
}

void Server::diagnose(Vehicle* v, const char* topic, const WireHeader& header, std::int32_t code,
                      const std::string& reason) {
  ++totals_.rejected;
  const std::uint64_t seq = v ? v->diagnostic_seq++ : unattached_diagnostic_seq_++;
  spdlog::debug("diagnostic {} vehicle '{}' t={} seq={}: {}", topic, header.vehicle_id, header.time, header.seq, reason);
  diagnostic_writer_.write(makeDiagnostic(topic, header, code, reason, seq));
}

template <class W, class S>
void Server::writeOrCount(W& writer, const S& sample) {
  try {
    writer.write(sample);
  } catch (const DdsError& e) {
    if (e.code() != DDS_RETCODE_TIMEOUT) throw;
    // A subscriber kept its KEEP_ALL history full for longer than kControlWriteBlocking.
    ++totals_.dropped_outputs;
    spdlog::warn("{}: a subscriber does not take its samples; one sample dropped ({} so far)", writer.topicName(),
                 totals_.dropped_outputs);
  }
}

// One input topic: take a bounded batch, decode each sample, find (or open) its vehicle's session,
// hand the sample over; whatever is refused gets a Diagnostic, and a refused GNSS sample its
// EpochAck (used = false) so that replay's flow control moves on.
template <class Sample, class Add>
bool Server::takeInput(Reader<Sample>& reader, std::size_t max_samples, const char* topic, std::uint64_t& received,
                       TopicCounts Vehicle::*counts, std::optional<GnssSource> acked_as, Add add) {
  SampleBatch<Sample> batch = reader.take(max_samples);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const Sample& s = batch[i];
    const std::string id(boundedView(s.vehicle_id));
    ++received;
    auto decoded = fromWire(s);
    Vehicle* v = vehicleFor(id, topic, decoded.header());
    if (v) totals_.lost += (v->*counts).loss.observe(batch.info(i).publication_handle, id, s.seq);
    std::optional<Refusal> refused;
    if (!decoded) {
      diagnose(v, topic, decoded.header(), decoded.code(), decoded.reason());
    } else if (v) {
      refused = add(v->session, s.seq, std::move(decoded).value());
      if (refused) diagnose(v, topic, WireHeader{id, s.time_ns, s.seq}, wire::diagnosticCode(refused->code), refused->reason);
    }
    if (v && (!decoded || refused)) {
      ++(v->*counts).rejected;
      ++(v->*counts).unjournaled;
      if (acked_as) acknowledge(*v, *acked_as, s.seq, s.time_ns, false);
    }
  }
  return batch.size() < max_samples;
}

bool Server::takeImu(Clock::time_point now) {
  return takeInput(imu_reader_, kImuBatch, topics::kImu, totals_.imu_received, &Vehicle::imu, std::nullopt,
                   [now](VehicleSession& session, std::uint64_t seq, ImuSample imu) {
                     return session.addImu(SequencedImu{seq, std::move(imu)}, now);
                   });
}

bool Server::takePseudoranges(Clock::time_point now) {
  return takeInput(epoch_reader_, kEpochBatch, topics::kPseudorangeEpoch, totals_.epochs_received, &Vehicle::epochs,
                   GnssSource::Pseudoranges, [now](VehicleSession& session, std::uint64_t seq, PseudorangeEpoch epoch) {
                     return session.addEpoch(GnssEpoch{seq, std::move(epoch)}, now);
                   });
}

bool Server::takeFixes(Clock::time_point now) {
  return takeInput(fix_reader_, kEpochBatch, topics::kPositionFix, totals_.fixes_received, &Vehicle::fixes,
                   GnssSource::Fix, [now](VehicleSession& session, std::uint64_t seq, PositionFix fix) {
                     return session.addEpoch(GnssEpoch{seq, std::move(fix)}, now);
                   });
}

bool Server::takeOdometry(Clock::time_point now) {
  return takeInput(odometry_reader_, kImuBatch, topics::kOdometry, totals_.odometry_received, &Vehicle::odometry,
                   std::nullopt, [now](VehicleSession& session, std::uint64_t seq, OdometrySample odometry) {
                     return session.addOdometry(SequencedOdometry{seq, std::move(odometry)}, now);
                   });
}

void Server::stepVehicles(Clock::time_point now, bool holds_may_expire, bool flush) {
  for (auto& [id, v] : vehicles_) {
    const SessionStep step = v->session.step(now, holds_may_expire, flush);
    commitJournal();
    if (!step.epochs.empty() || !step.imu_rejections.empty() || !step.odometry_rejections.empty()) {
      publish(*v, step);
      markPublished(*v);
    }
  }
}

void Server::publish(Vehicle& v, const SessionStep& step) {
  const std::string& id = v.session.id();
  for (const RejectedImu& r : step.imu_rejections) {
    ++v.imu.rejected;
    diagnose(&v, topics::kImu, WireHeader{id, r.time, r.seq}, wire::diagnosticCode(r.refusal.code), r.refusal.reason);
  }
  for (const RejectedImu& r : step.odometry_rejections) {
    ++v.odometry.rejected;
    diagnose(&v, topics::kOdometry, WireHeader{id, r.time, r.seq}, wire::diagnosticCode(r.refusal.code),
             r.refusal.reason);
  }
  for (const EpochOutcome& epoch : step.epochs) {
    const bool pseudoranges = epoch.source == GnssSource::Pseudoranges;
    const char* topic = pseudoranges ? topics::kPseudorangeEpoch : topics::kPositionFix;
    for (const EstimatorOutcome& e : epoch.estimators) {
      OutputContext context{id, e.kind, e.window, pseudoranges ? v.session.systemsSeen() : std::uint8_t{0},
                            e.adaptive_window};
      const EpochResult& r = e.result;
      if (r.refusal) {
        diagnose(&v, topic, WireHeader{id, epoch.time, epoch.seq}, wire::diagnosticCode(r.refusal->code),
                 fmt::format("{}: {}", estimatorName(e.kind), r.refusal->reason));
        continue;
      }
      estimate_writer_.write(makeEstimate(context, r.newest, v.estimate_seq++, r.degraded));
      const StateEstimate* at = &r.newest;
      if (r.inserted)
        for (const StateEstimate& s : r.window)
          if (s.time == r.time) at = &s;
      residuals_writer_.write(makeResiduals(context, r.time, r.residuals, *at, v.residuals_seq++));
      if (isFactorGraph(e.kind)) {
        window_writer_.write(makeSmoothedWindow(context, r.window, v.window_seq++));
        for (const StateEstimate& d : r.departed) final_writer_.write(makeFinalState(context, d, v.final_seq++));
      }
    }
    const bool used = epoch.usedByAny();
    if (!epoch.estimators.empty() && !used) ++(pseudoranges ? v.epochs : v.fixes).rejected;
    ++totals_.epochs_processed;
    acknowledge(v, epoch.source, epoch.seq, epoch.time, used);
  }
}

void Server::publishRetired(Vehicle& v, const std::vector<RetiredWindow>& retired) {
  for (const RetiredWindow& w : retired) {
    const OutputContext context{v.session.id(), w.kind, w.window, w.clock_mask};
    for (const StateEstimate& s : w.states) final_writer_.write(makeFinalState(context, s, v.final_seq++));
  }
}

void Server::acknowledge(Vehicle& v, GnssSource source, std::uint64_t epoch_seq, GpsNanos time, bool used) {
  writeOrCount(ack_writer_, makeEpochAck(v.session.id(), source, epoch_seq, time, used, v.ack_seq++));
}

void Server::takeControl() {
  SampleBatch<canyon_v1_ControlRequest> batch = control_reader_.take(kControlBatch);
  for (const canyon_v1_ControlRequest& sample : batch) {
    const ControlRequest request = controlRequestFromWire(sample);
    const auto it = vehicles_.find(request.vehicle_id);
    Vehicle* v = it == vehicles_.end() ? nullptr : it->second.get();
    std::vector<std::string> served;
    for (const auto& [id, vehicle] : vehicles_) served.push_back(id);
    const ControlResponse answer = control_desk_.answer(request, v ? &v->session : nullptr, served);
    commitJournal();
    if (!answer.repeated) ++totals_.control_requests;
    if (v) {
      publishRetired(*v, v->session.takeRetired());
      markPublished(*v);
    }
    if (answer.refusal)
      diagnose(v, topics::kControlRequest, WireHeader{request.vehicle_id, request.time, request.seq},
               wire::diagnosticCode(answer.refusal->code), answer.refusal->reason);
    for (const ControlReply& reply : answer.replies)
      writeOrCount(reply_writer_, makeControlReply(request, reply, v ? v->reply_seq++ : unattached_reply_seq_++));
  }
}

void Server::publishStatusIfDue(Clock::time_point now, bool force) {
  if (!force && now < next_status_) return;
  next_status_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.status_period_s));
  const double uptime = std::chrono::duration<double>(now - started_).count();
  const std::uint64_t memory = residentMemoryBytes();
  if (vehicles_.empty()) {
    // No vehicle yet: the server's own status (vehicle_id empty, no estimators), so that a status
    // query can tell a running server that serves nothing yet from no server at all.
    OwnedSample<canyon_v1_Status> status;
    copyTruncated(status->server_id, server_id_);
    status->seq = unattached_status_seq_++;
    status->uptime_s = uptime;
    status->memory_bytes = memory;
    status_writer_.write(status);
    return;
  }
  for (auto& [id, v] : vehicles_) {
    OwnedSample<canyon_v1_Status> status;
    copyTruncated(status->vehicle_id, id);
    copyTruncated(status->server_id, server_id_);
    status->time_ns = v->session.newestEpochTime();
    status->seq = v->status_seq++;
    status->uptime_s = uptime;
    status->memory_bytes = memory;
    const std::vector<EstimatorState> states = v->session.estimatorStates();
    allocateSequence(status->estimators, static_cast<std::uint32_t>(states.size()));
    for (std::size_t i = 0; i < states.size(); ++i) {
      canyon_v1_EstimatorStatus& e = status->estimators._buffer[i];
      e.estimator = wireEstimatorCode(states[i].kind);
      e.enabled = states[i].enabled;
      const wire::WireWindow window = wire::windowToWire(states[i].window);
      e.batch = window.batch;
      e.window_s = window.window_s;
      e.states = static_cast<std::uint32_t>(states[i].states);
      e.factors = static_cast<std::uint32_t>(states[i].factors);
      e.updates = states[i].updates;
      e.latency_p50_us = states[i].latency_p50_s * 1e6;
      e.latency_p99_us = states[i].latency_p99_s * 1e6;
      e.latency_max_us = states[i].latency_max_s * 1e6;
      e.cpu_p50_us = states[i].cpu_p50_s * 1e6;
      e.cpu_p99_us = states[i].cpu_p99_s * 1e6;
      e.cpu_max_us = states[i].cpu_max_s * 1e6;
      e.strapdown = states[i].strapdown;
      e.aligned = states[i].aligned_since.has_value();
      e.aligned_since_ns = states[i].aligned_since.value_or(0);
      putAdaptiveWindow(states[i].adaptive, e.adaptive_window, e.adaptive_min_s, e.adaptive_max_s);
    }
    auto counts = [](canyon_v1_TopicCounts& out, const TopicCounts& in) {
      out.received = in.received();
      out.rejected = in.rejected;
      out.lost = in.lost();
    };
    counts(status->imu, v->imu);
    counts(status->pseudorange_epoch, v->epochs);
    counts(status->position_fix, v->fixes);
    counts(status->odometry, v->odometry);
    status_writer_.write(status);
  }
}

void Server::shutdown() {
  const Clock::time_point start = Clock::now();
  const auto budget = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.shutdown_timeout_s));
  const Clock::time_point deadline = start + budget;
  spdlog::info("stopping: draining input, processing pending epochs");
  // Whatever arrived before the stop: take until the readers are empty (bounded by the deadline).
  int passes = 0;
  while (Clock::now() < deadline) {
    const auto received = [&] {
      return totals_.imu_received + totals_.epochs_received + totals_.fixes_received + totals_.odometry_received;
    };
    const std::uint64_t before = received();
    const Clock::time_point now = Clock::now();
    const bool drained = takeImu(now) & takePseudoranges(now) & takeFixes(now) & takeOdometry(now);
    stepVehicles(now, drained, false);
    ++passes;
    if (drained && before == received()) break;
  }
  stepVehicles(Clock::now(), true, true);  // epochs still waiting for IMU: process them now
  takeControl();
  publishStatusIfDue(Clock::now(), true);
  // The states still in the windows are final now: a recorder gets every state's final value.
  std::size_t final_states = 0;
  for (auto& [id, v] : vehicles_) {
    const std::vector<RetiredWindow> retired = v->session.finish();
    for (const RetiredWindow& w : retired) final_states += w.states.size();
    publishRetired(*v, retired);
    // A drive that ended cleanly has nothing to rebuild: its windows' states are final now.
    if (journal_) journal_->forget(id);
  }
  // Nothing in flight may be lost: wait for every reader to acknowledge (bounded).
  const auto remaining = [&] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::max(Clock::duration::zero(), deadline - Clock::now()));
  };
  bool acked = true;
  acked &= ack_writer_.waitForAcks(remaining());
  acked &= estimate_writer_.waitForAcks(remaining());
  acked &= window_writer_.waitForAcks(remaining());
  acked &= final_writer_.waitForAcks(remaining());
  acked &= residuals_writer_.waitForAcks(remaining());
  acked &= diagnostic_writer_.waitForAcks(remaining());
  acked &= status_writer_.waitForAcks(remaining());
  acked &= reply_writer_.waitForAcks(remaining());
  spdlog::info("stopped after {} drain passes: {} IMU samples, {} pseudorange epochs, {} fixes, {} odometry samples "
               "received; {} epochs "
               "processed, {} samples rejected, {} lost; {} final states of open windows published; outputs {}acknowledged",
               passes, totals_.imu_received, totals_.epochs_received, totals_.fixes_received, totals_.odometry_received,
               totals_.epochs_processed,
               totals_.rejected, totals_.lost, final_states, acked ? "" : "NOT all ");
}

}  // namespace canyon
