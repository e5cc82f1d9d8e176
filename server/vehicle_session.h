#pragma once
// VehicleSession: everything the server keeps for one vehicle id: the time aligner and one
// estimator per enabled kind, all fed the same aligned stream (IMU and odometry to all, pseudorange epochs to
// the tightly coupled, fixes to the loosely coupled ones) in exactly the order the offline runner
// feeds them, so that their results are the offline runner's. Control orders (window, enable,
// disable, reset) apply between epochs, so a change takes effect before the next one.
// No DDS here: the server translates wire samples into these calls and outcomes into samples.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/control_order.h"
#include "server/gnss_epoch.h"
#include "server/journal.h"
#include "server/latency_window.h"
#include "server/server_options.h"
#include "server/time_aligner.h"
#include "solver/estimation/estimator.h"
#include "solver/estimation/window_config.h"
#include "solver/estimation/window_policy.h"
#include "solver/refusal.h"

namespace canyon {

struct SessionOptions {
  std::vector<EstimatorKind> estimators{std::begin(kAllEstimators), std::end(kAllEstimators)};  // enabled at start
  EstimatorOptions estimator;
  WindowConfig window;  // adaptive: the factor graphs start adaptive; its bounds are a switch's defaults
  AlignmentOptions alignment;
  std::size_t latency_samples = 1000;
};

// What one estimator made of one epoch.
struct EstimatorOutcome {
  EstimatorKind kind = EstimatorKind::EkfLc;
  EpochResult result;
  std::optional<Window> window;  // in force for this epoch (none for a filter)
  bool adaptive_window = false;  // window was chosen by the adaptive policy
};

// One GNSS epoch processed: the outcome of every enabled estimator of its coupling.
struct EpochOutcome {
  GnssSource source = GnssSource::Pseudoranges;
  std::uint64_t seq = 0;
  GpsNanos time = 0;
  std::vector<EstimatorOutcome> estimators;
  bool usedByAny() const;
};

struct RejectedImu {
  std::uint64_t seq = 0;
  GpsNanos time = 0;
  Refusal refusal;
};

struct SessionStep {
  std::vector<EpochOutcome> epochs;
  std::vector<RejectedImu> imu_rejections;  // refused by the estimators (after the aligner took them)
  std::vector<RejectedImu> odometry_rejections;  // the same for odometry samples
};

// The states a factor graph still held when it stopped (shutdown, disable, reset): their values
// are final, so each is published as a FinalState like a state that left the window.
struct RetiredWindow {
  EstimatorKind kind = EstimatorKind::FgoTc;
  Window window = Window::batch();  // in force when it stopped
  std::uint8_t clock_mask = 0;  // systemsSeen() when it stopped, for a tightly coupled one
  std::vector<StateEstimate> states;  // oldest first
};

struct EstimatorState {
  EstimatorKind kind = EstimatorKind::EkfLc;
  bool enabled = false;
  std::optional<Window> window;  // none for a filter
  std::optional<AdaptiveWindowOptions> adaptive;  // the policy's bounds when it chooses the window
  std::size_t states = 0;
  std::size_t factors = 0;
  std::uint64_t updates = 0;
  double latency_p50_s = 0;            // wall time per update, over the last latency_samples updates
  double latency_p99_s = 0;
  double latency_max_s = 0;
  double cpu_p50_s = 0;                // CPU time of the session's thread per update, same updates
  double cpu_p99_s = 0;
  double cpu_max_s = 0;
  bool strapdown = false;                // imu.mechanisation strapdown (with the IMU in use)
  std::optional<GpsNanos> aligned_since; // strapdown: the time of its first INS state; none before
};

class VehicleSession {
 public:
  VehicleSession(std::string vehicle_id, SessionOptions options);

  const std::string& id() const { return id_; }

  std::optional<Refusal> addImu(const SequencedImu& imu, WallClock::time_point now);
  std::optional<Refusal> addEpoch(GnssEpoch epoch, WallClock::time_point now);
  std::optional<Refusal> addOdometry(const SequencedOdometry& odometry, WallClock::time_point now);
  // Feeds the estimators what the aligner releases (see TimeAligner::release).
  SessionStep step(WallClock::time_point now, bool holds_may_expire, bool flush);

  // From now on every sample released to the estimators and every state-changing control order
  // is appended to `journal` before it is used (nullptr: no journal). The caller commits.
  void journalTo(Journal* journal) { journal_ = journal; }
  // Rebuilding after a restart: one journaled entry, applied as it was the first time (a sample
  // straight to the estimators, an order through control()), so that after the last entry the
  // session is the one that was journaled. A PublishedMark changes nothing.
  SessionStep replay(const JournalEntry& entry);

  // A disable or reset of a factor graph retires its window (see takeRetired).
  ControlOutcome control(const ControlOrder& order);
  // The windows retired by control orders since the last call.
  std::vector<RetiredWindow> takeRetired();
  // At shutdown: retires every factor graph still running (after the last epoch was processed)
  // and returns everything not yet taken. The session estimates nothing afterwards.
  std::vector<RetiredWindow> finish();

  std::vector<EstimatorState> estimatorStates() const;  // the four kinds, in kind order
  const Estimator* estimator(EstimatorKind kind) const;  // nullptr when disabled
  std::optional<Window> window(EstimatorKind kind) const;  // none for a filter
  // smoother.adaptive_window of the config: the bounds of a switch to adaptive that names none.
  const AdaptiveWindowOptions& adaptiveWindowDefaults() const { return options_.window.adaptive_window; }
  GpsNanos newestEpochTime() const { return newest_epoch_time_; }
  // Bit i set: system i (GnssSystem order) appeared in this vehicle's pseudorange epochs.
  std::uint8_t systemsSeen() const { return systems_seen_; }
  std::optional<WallClock::time_point> nextHoldExpiry() const { return aligner_.nextHoldExpiry(); }
  std::size_t pendingEpochs() const { return aligner_.pendingEpochs(); }

 private:
  struct Slot {
    std::unique_ptr<Estimator> estimator;  // null: disabled
    std::optional<WindowPolicy> window;    // a factor graph's, kept while it is disabled; none for a filter
    LatencyWindow latency;
    LatencyWindow cpu;
    std::uint64_t updates = 0;
    std::optional<GpsNanos> aligned_since;  // the first epoch its INS was aligned at (reset by a restart)
  };
  Slot& slot(EstimatorKind kind) { return slots_[static_cast<std::size_t>(kind)]; }
  const Slot& slot(EstimatorKind kind) const { return slots_[static_cast<std::size_t>(kind)]; }
  void start(EstimatorKind kind);
  void retire(EstimatorKind kind);  // keeps a factor graph's held states in retired_
  void feedImu(const SequencedImu& imu, SessionStep& step);
  void feedEpoch(const GnssEpoch& epoch, SessionStep& step);
  void feedOdometry(const SequencedOdometry& odometry, SessionStep& step);
  // Hands a sample to every running estimator; the first refusal, named by its estimator.
  template <class Add>
  std::optional<std::string> feedAll(Add add);
  ControlOutcome describe(std::optional<EstimatorKind> kind) const;

  std::string id_;
  SessionOptions options_;
  TimeAligner aligner_;
  std::array<Slot, 4> slots_;
  GpsNanos newest_epoch_time_ = 0;
  std::uint8_t systems_seen_ = 0;
  std::vector<RetiredWindow> retired_;
  Journal* journal_ = nullptr;
};

}  // namespace canyon
