#pragma once
// One of the paper's four GNSS/INS integrations fed with a time-ordered sample stream.
// Estimator owns what the four share: the IMU buffer and its integration between epochs, the
// measurement factors of each epoch, initialisation from the first GNSS solution and the
// residuals; the EKF and FGO backends differ only in how they solve.
// State keys are the states' GPS times in nanoseconds, so a late epoch can take its place between
// two held states (the factor graph inserts it; the EKF, a filter, refuses it as late).
// With imu.mechanisation strapdown the state is the strapdown INS's (core/state_layout.h): the
// base aligns it (StrapdownAlignment) and refuses the epochs before; the backends predict it.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solver/core/estimator_options.h"
#include "solver/core/factor.h"
#include "solver/core/process_model.h"
#include "solver/core/state_manifold.h"
#include "solver/estimation/self_tuning_mixture.h"
#include "solver/estimation/stuck_imu_detector.h"
#include "solver/estimation/strapdown_alignment.h"
#include "solver/factors/antenna_offset.h"
#include "solver/ins/imu_interval.h"
#include "solver/estimation/odometry_buffer.h"
#include "solver/measurements.h"
#include "solver/or_refusal.h"
#include "solver/window.h"

namespace canyon {

enum class EstimatorKind { EkfLc, EkfTc, FgoLc, FgoTc };
constexpr EstimatorKind kAllEstimators[] = {EstimatorKind::EkfLc, EstimatorKind::EkfTc, EstimatorKind::FgoLc,
                                            EstimatorKind::FgoTc};

std::string_view estimatorName(EstimatorKind k);  // "ekf-lc", "ekf-tc", "fgo-lc", "fgo-tc"
std::optional<EstimatorKind> parseEstimatorKind(std::string_view name);
inline Coupling couplingOf(EstimatorKind k) {
  return (k == EstimatorKind::EkfLc || k == EstimatorKind::FgoLc) ? Coupling::Loose : Coupling::Tight;
}
inline bool isFactorGraph(EstimatorKind k) { return k == EstimatorKind::FgoLc || k == EstimatorKind::FgoTc; }

struct StateEstimate {
  StateKey key = 0;
  GpsNanos time = 0;
  VecX state;
  Mat3 position_covariance = Mat3::Constant(std::numeric_limits<double>::quiet_NaN());  // NaN: not computed
  // Strapdown states only (NaN otherwise, and where not computed): the attitude's on its body-frame
  // tangent (rad^2) and the gyro bias's ((rad/s)^2).
  Mat3 attitude_covariance = Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
  Mat3 gyro_bias_covariance = Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
};

struct SatelliteResidual {
  GnssSystem system = GnssSystem::GPS;
  int prn = 0;
  double residual = 0;  // m, measured minus predicted at the estimate
  double sigma = 0;     // m, the factor's standard deviation
  double weight = 1;    // robust IRLS weight
};

struct EpochResiduals {
  std::vector<SatelliteResidual> satellites;  // tight coupling
  Vec3 fix = Vec3::Zero();                    // loose coupling, ECEF, measured minus estimated
  Mat3 fix_covariance = Mat3::Zero();         // loose coupling, ECEF m^2: the covariance the fix was weighted with
  double lc_norm = 0;                          // the paper's (34)
  double tc_mean = 0;                          // the paper's (35)
};

struct EpochResult {
  std::optional<Refusal> refusal;      // why the epoch was not used; none when it was
  bool accepted() const { return !refusal; }
  std::string solve_problem;           // accepted, but its update failed and the estimate was kept
  bool late = false;                   // older than the newest state: inserted, or refused as late
  bool inserted = false;               // late and inserted into the window (FGO)
  GpsNanos time = 0;                   // the epoch's time (the newest state's unless inserted)
  StateEstimate newest;                // the real-time estimate
  std::vector<StateEstimate> window;   // FGO: every active state, oldest first (EKF: the newest)
  std::vector<StateEstimate> departed; // FGO: states that left the window in this epoch (final)
  EpochResiduals residuals;
  int iterations = 0;
  bool converged = true;               // FGO: the update ended converged (SmootherSummary::termination)
  int excluded = 0;                    // EKF: measurements the consistency check left out
  int rank_deficiency = 0;
  bool used_imu = false;
  bool aligned = false;                // strapdown: the INS is aligned (it has a state); AHRS: always false
  std::uint32_t degraded = 0;          // accepted: why its estimate is degraded (degraded.h bits); 0 = not
  double seconds = 0;                  // processing time of this epoch
};

class Estimator {
 public:
  static std::unique_ptr<Estimator> create(EstimatorKind kind, const EstimatorOptions& options);
  virtual ~Estimator() = default;

  EstimatorKind kind() const { return kind_; }
  Coupling coupling() const { return couplingOf(kind_); }
  bool initialized() const { return initialized_; }
  const EstimatorOptions& options() const { return options_; }
  // imu.mechanisation strapdown with the IMU in use: the state holds attitude and gyro bias.
  bool strapdown() const { return alignment_.has_value(); }
  int stateDimension() const;

  // IMU samples must come in time order; an out-of-order or non-finite sample is refused.
  std::optional<Refusal> addImu(const ImuSample& sample);
  // A GNSS epoch. Tightly coupled estimators use pseudorange epochs and loosely coupled ones use
  // fixes; the other kind is refused with a reason. An epoch older than the newest state is late:
  // the factor graph inserts it between the held states around it when it lies inside the window
  // (and inside the IMU kept for that); otherwise, and always for the EKF, it is refused with
  // late = true and the reason.
  // Odometry samples must come in time order; a non-finite sample, one with a variance that is not
  // positive, or an out-of-order one is refused with the reason. They are buffered and used by the
  // next GNSS epochs (docs/models.md, "Odometry"), not by late ones.
  std::optional<Refusal> addOdometry(const OdometrySample& sample);
  EpochResult addPseudoranges(const PseudorangeEpoch& epoch);
  EpochResult addFix(const PositionFix& fix);

  // The window, for reports. Only a factor graph has one (it is its smoother's;
  // FgoEstimator::setWindow changes it); a filter has none and cannot be given one.
  virtual std::optional<Window> window() const { return std::nullopt; }
  // Every state still held (FGO: the window; EKF: the current state), oldest first.
  virtual std::vector<StateEstimate> heldStates() const = 0;
  // The real-time estimate carried forward to `time` by the motion model and the IMU buffered
  // since the newest state, without a measurement: dead reckoning through a GNSS outage.
  // nullopt before the first state and for a time not after the newest.
  virtual std::optional<StateEstimate> predictedAt(GpsNanos) const = 0;

 protected:
  Estimator(EstimatorKind kind, const EstimatorOptions& options);

  virtual void initializeState(StateKey key, GpsNanos time, const VecX& mean, const VecX& sigmas) = 0;
  // Adds the state `key` at `time` (predicted from the newest state unless this is the first),
  // the measurement factors, and solves. Fills newest/window/departed/iterations.
  virtual void processEpoch(StateKey key, GpsNanos time, const std::optional<ProcessModel>& transition,
                            const std::vector<FactorPtr>& measurements, EpochResult& result) = 0;
  virtual VecX newestState() const = 0;
  // The newest state's velocity covariance, for a model that holds that velocity fixed (a
  // filter's yaw-rate update). Default: none known (a smoother re-estimates the state itself).
  virtual Mat3 newestVelocityCovariance() const { return Mat3::Zero(); }
  // Inserts a state at `time` (older than the newest) with its measurement factors and solves,
  // filling `result` as processEpoch does. Refuses, changing nothing, when it cannot. Default: a
  // filter cannot.
  virtual std::optional<Refusal> insertEpoch(GpsNanos time, const std::vector<FactorPtr>& measurements,
                                             EpochResult& result);
  // IMU samples older than this time are no longer needed (the one at or before it is kept).
  // Default: the newest epoch; a smoother keeps the IMU of its window for late insertions.
  virtual GpsNanos imuNeededFrom() const { return last_epoch_time_; }

  // The transition from a state at t0 to one at t1 from the buffered IMU samples, with R_GL and
  // gravity taken at `anchor` (ECEF): the model processEpoch receives for consecutive epochs.
  ProcessModel transitionBetween(GpsNanos t0, GpsNanos t1, const Vec3& anchor) const;
  // Time of the oldest buffered IMU sample (nullopt when none are buffered).
  std::optional<GpsNanos> oldestBufferedImu() const;
  // Strapdown: the IMU intervals covering [t0, t1] from the buffered samples. When the newest
  // sample is older than t1 by at most imu.max_gap_s it is held to t1 (an epoch may arrive just
  // before the IMU sample at its time). Refused when the IMU does not cover the interval.
  ins::ImuIntervals strapdownIntervals(GpsNanos t0, GpsNanos t1) const;
  // How an update moves a state: strapdown states retract their attitude on SO(3).
  StateManifold stateManifold() const;
  GpsNanos lastEpochTime() const { return last_epoch_time_; }

 private:
  struct FirstState { VecX mean; VecX sigmas; };
  // `position` is the antenna's; a strapdown start places the IMU at the lever arm from it.
  FirstState firstState(const Vec3& position, const std::array<double, kNumSystems>* clocks,
                        const std::array<bool, kNumSystems>* present, const AlignedStart* aligned) const;
  // Strapdown before the first state: the alignment's start at this epoch, or the refusal.
  OrRefusal<AlignedStart> alignAt(GpsNanos time, const Vec3& antenna, const Mat3& covariance);
  // The lever arm for GNSS factors on a strapdown state (none when it is zero or in AHRS mode).
  std::optional<AntennaOffset> antennaOffset() const;
  EpochResult processMeasurements(GpsNanos time, std::vector<FactorPtr> factors, const FirstState* first);
  // The degraded bits every accepted epoch can have (gap, rejections, IMU, solve), at its end.
  std::uint32_t degradedReasons(const EpochResult& result, GpsNanos previous_epoch) const;
  // The epoch without the clock jumps taken out so far.
  PseudorangeEpoch withoutClockJumps(const PseudorangeEpoch& epoch) const;
  EpochResult processLate(GpsNanos time, std::vector<FactorPtr> factors);
  // Refused when no observation is usable.
  OrRefusal<std::vector<FactorPtr>> pseudorangeFactors(const PseudorangeEpoch& epoch, StateKey key,
                                                       const Vec3& position) const;
  // The odometry factors of the epoch at `time` on the state keyed `time` (and the previous one).
  std::vector<FactorPtr> odometryFactors(GpsNanos time, const Vec3& anchor) const;
  EpochResiduals residualsAt(const VecX& state, const std::vector<FactorPtr>& factors) const;
  void pruneImu(GpsNanos before);
  void feedAlignmentThrough(GpsNanos time);

  EstimatorKind kind_;
  EstimatorOptions options_;
  bool initialized_ = false;
  GpsNanos last_epoch_time_ = 0;
  std::vector<ImuSample> imu_;
  std::optional<SelfTuningMixture> mixture_;  // pseudorange_loss kind mixture
  std::optional<StrapdownAlignment> alignment_;  // strapdown mode only
  // The newest IMU sample the alignment has taken. It takes the samples up to each epoch it is
  // asked about, never ones that arrived ahead of that epoch, so that the alignment is the same
  // whatever order the server receives the topics in.
  GpsNanos alignment_fed_through_ = 0;
  OdometryBuffer odometry_;
  StuckImuDetector stuck_imu_;
  // Tight coupling: the receiver clock jumps taken out so far (clock_jump.h), subtracted from
  // every pseudorange after them.
  double clock_jump_m_ = 0;
};

}  // namespace canyon
