#pragma once
// Server: canyon-server's DDS side, in one visible place. It subscribes to the input topics (IMU,
// pseudorange epochs, position fixes) and to control requests, turns wire samples into solver
// types (rejecting bad ones with a Diagnostic), hands them to one VehicleSession per vehicle id,
// and publishes what the sessions produce: estimates, smoothed windows, final states, residuals,
// an EpochAck per GNSS sample (processed or rejected), control replies, and a Status per vehicle
// every status_period_s (one with an empty vehicle id while it serves none).
// Every state a factor graph held gets exactly one FinalState: when it leaves the window, or when
// the window stops (the estimator is disabled or reset, or the server shuts down).
// One thread; every wait is bounded. run() returns after stop was requested and the server has
// drained its readers, processed pending epochs, published the final states of every window and
// waited (bounded) for acks.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "idl/conversions/decoded.h"
#include "idl/dds.h"
#include "idl/loss_counter.h"
#include "server/control_desk.h"
#include "server/server_options.h"
#include "server/vehicle_session.h"

namespace canyon {

// Totals over all vehicles, for logs and tests.
struct ServerTotals {
  std::uint64_t imu_received = 0;
  std::uint64_t epochs_received = 0;   // pseudorange epochs
  std::uint64_t fixes_received = 0;
  std::uint64_t odometry_received = 0;
  std::uint64_t rejected = 0;          // input samples a Diagnostic was published for
  std::uint64_t lost = 0;              // gaps in input seq
  std::uint64_t epochs_processed = 0;  // GNSS epochs acknowledged
  std::uint64_t control_requests = 0;
  std::uint64_t dropped_outputs = 0;   // acks/replies not sent because a reader stayed full
};

class Server {
 public:
  // Creates every DDS entity. Throws DdsError (or std::invalid_argument for bad options).
  explicit Server(ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Serves until `stop` is true, then shuts down cleanly (see the header comment).
  void run(const std::atomic<bool>& stop);

  const ServerTotals& totals() const { return totals_; }
  const std::string& serverId() const { return server_id_; }

 private:
  struct TopicCounts {
    LossCounter loss;
    std::uint64_t rejected = 0;
    std::uint64_t unjournaled = 0;  // of the rejected: refused on arrival, so not in the journal
    // Counted before a restart (rebuilt from the journal; see server/input_tally.h).
    std::uint64_t received_before = 0, lost_before = 0;
    std::uint64_t received() const { return received_before + loss.received(); }
    std::uint64_t lost() const { return lost_before + loss.lost(); }
  };
  struct Vehicle;  // session, counters and output sequence numbers of one vehicle id
  using Clock = std::chrono::steady_clock;

  void pump(bool flush);
  bool takeImu(Clock::time_point now);          // true when the reader had nothing more
  bool takePseudoranges(Clock::time_point now);
  bool takeFixes(Clock::time_point now);
  bool takeOdometry(Clock::time_point now);
  void takeControl();
  void stepVehicles(Clock::time_point now, bool holds_may_expire, bool flush);
  void publishStatusIfDue(Clock::time_point now, bool force);
  void shutdown();

  Vehicle* vehicleFor(const std::string& id, const char* topic, const WireHeader& header);
  Vehicle& openSession(const std::string& id);
  // Rebuilds every vehicle the journal holds (see server/journal.h), republishing what was
  // journaled after the last published mark.
  void rebuildFromJournal();
  // The journal's open transaction ends before the outputs that reveal it are published.
  void commitJournal();
  void markPublished(const Vehicle& v);
  // The Status counters continue from the journal's newest mark and the samples it holds.
  void restoreCounts(Vehicle& v, const JournalContents& contents, std::size_t published_through);
  void publish(Vehicle& v, const SessionStep& step);
  // A FinalState for every state of windows that stopped (disable, reset, shutdown).
  void publishRetired(Vehicle& v, const std::vector<RetiredWindow>& retired);
  // The EpochAck for a GNSS sample the server is done with (processed or rejected).
  void acknowledge(Vehicle& v, GnssSource source, std::uint64_t epoch_seq, GpsNanos time, bool used);
  void diagnose(Vehicle* v, const char* topic, const WireHeader& header, std::int32_t code, const std::string& reason);
  template <class W, class S>
  void writeOrCount(W& writer, const S& sample);
  template <class Sample, class Add>
  bool takeInput(Reader<Sample>& reader, std::size_t max_samples, const char* topic, std::uint64_t& received,
                 TopicCounts Vehicle::*counts, std::optional<GnssSource> acked_as, Add add);
  dds_time_t waitDeadline(Clock::time_point now) const;

  ServerOptions options_;
  std::string server_id_;
  Clock::time_point started_;
  Clock::time_point next_status_;

  Participant participant_;
  Reader<canyon_v1_ImuSample> imu_reader_;
  Reader<canyon_v1_PseudorangeEpoch> epoch_reader_;
  Reader<canyon_v1_PositionFix> fix_reader_;
  Reader<canyon_v1_OdometrySample> odometry_reader_;
  Reader<canyon_v1_ControlRequest> control_reader_;
  Writer<canyon_v1_Estimate> estimate_writer_;
  Writer<canyon_v1_SmoothedWindow> window_writer_;
  Writer<canyon_v1_FinalState> final_writer_;
  Writer<canyon_v1_Residuals> residuals_writer_;
  Writer<canyon_v1_Diagnostic> diagnostic_writer_;
  Writer<canyon_v1_Status> status_writer_;
  Writer<canyon_v1_EpochAck> ack_writer_;
  Writer<canyon_v1_ControlReply> reply_writer_;
  std::vector<Entity> conditions_;  // one read condition per reader, attached to waitset_
  WaitSet waitset_;

  std::map<std::string, std::unique_ptr<Vehicle>> vehicles_;
  std::uint64_t unattached_diagnostic_seq_ = 0;  // diagnostics about ids without a session
  std::uint64_t unattached_reply_seq_ = 0;
  std::uint64_t unattached_status_seq_ = 0;  // statuses while no vehicle is served
  std::unique_ptr<Journal> journal_;  // null: no journal
  ControlDesk control_desk_;  // decodes, executes (through the sessions) and remembers control requests
  ServerTotals totals_;
};

}  // namespace canyon
