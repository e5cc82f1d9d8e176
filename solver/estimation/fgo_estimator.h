#pragma once
// FGO-LC / FGO-TC on a factor-graph smoother (the reference re-solve, or the incremental one).
// A late epoch (older than the newest state, inside the window) is inserted where it belongs: the
// transition factor between its neighbours is replaced by two, integrated from the IMU samples of
// the window, which is why the IMU of the window is kept (bounded by retention_s). A transition is
// anchored (R_GL, gravity) at the filtered estimate of its first state; in order, the late state
// and every state after it would have had filtered estimates that knew its data, so those are
// rebuilt forward from the late state and the transitions after it re-anchored: the graph becomes
// the one the epochs would have built in order.
// Strapdown (imu.mechanisation strapdown): states carry attitude and gyro bias on the strapdown
// manifold, and consecutive states are joined by the strapdown interval's factors (preintegration,
// bias and clock random walks; strapdown_interval.h) over Estimator::strapdownIntervals, or by
// the constant-velocity StrapdownWithoutImuFactor where the IMU has a gap. Their "anchor" is the
// estimate of the first state the preintegration was built at (its biases and gravitation).
#include "solver/estimation/estimator.h"

#include <map>
#include <memory>

#include "solver/core/smoother.h"

namespace canyon {

class FgoEstimator final : public Estimator {
 public:
  FgoEstimator(EstimatorKind kind, const EstimatorOptions& options);
  // The window is the smoother's; it takes effect at the next update.
  void setWindow(Window window) { smoother_->setWindow(window); }
  std::optional<Window> window() const override { return smoother_->window(); }
  std::vector<StateEstimate> heldStates() const override;
  // The newest estimate carried to `time`: AHRS and constant velocity by the transition model of
  // the IMU buffered since, strapdown by the ES-EKF's mechanisation (strapdown_prediction.h) from
  // its marginal covariance. nullopt before the first state and for a time not after the newest.
  std::optional<StateEstimate> predictedAt(GpsNanos time) const override;
  const Smoother& smoother() const { return *smoother_; }
  // The estimator as a factor graph, or nullptr for a filter (which has no window to set).
  static FgoEstimator* asFactorGraph(Estimator* estimator) { return dynamic_cast<FgoEstimator*>(estimator); }

 protected:
  void initializeState(StateKey key, GpsNanos time, const VecX& mean, const VecX& sigmas) override;
  void processEpoch(StateKey key, GpsNanos time, const std::optional<ProcessModel>& transition,
                    const std::vector<FactorPtr>& measurements, EpochResult& result) override;
  VecX newestState() const override { return smoother_->value(smoother_->newestKey()); }
  std::optional<Refusal> insertEpoch(GpsNanos time, const std::vector<FactorPtr>& measurements,
                                     EpochResult& result) override;
  GpsNanos imuNeededFrom() const override;

 private:
  // The factors into a state from its predecessor, and the estimate of the predecessor they were
  // built at (AHRS: R_GL and gravity at its position; strapdown: the preintegration's biases and
  // gravitation), needed to rebuild the first half identically when a late state splits them.
  struct Transition {
    std::vector<FactorPtr> factors;
    VecX anchor;
  };
  // A state's filtered estimate: its value and marginal covariance right after the update of its
  // own epoch, i.e. given the data up to it (what the next transition was anchored at).
  struct Filtered {
    VecX value;
    MatX covariance;
    std::vector<FactorPtr> measurements;  // the epoch's own factors
  };
  // How state `to` follows from state `from`: the factors joining them built at `anchor`, and
  // the motion over the interval for the filtered estimates (AHRS: the process model; strapdown:
  // the IMU intervals, refused where the IMU does not cover it).
  struct Link {
    std::vector<FactorPtr> factors;
    VecX predicted;  // state `to` predicted from `anchor`
    ProcessModel model;
    ins::ImuIntervals imu;
    double dt = 0;
    bool used_imu = false;
  };
  Link linkBetween(StateKey from, GpsNanos from_time, StateKey to, GpsNanos to_time, const VecX& anchor) const;
  Link strapdownLink(StateKey from, GpsNanos from_time, StateKey to, GpsNanos to_time, const VecX& anchor) const;
  // `mean` and `covariance` of state `from` carried over the link to state `to`.
  void predictAlong(const Link& link, VecX& mean, MatX& covariance) const;
  // Returns the newest state's full marginal covariance.
  MatX solveAndReport(EpochResult& result);
  // The filtered estimate a state would have had in order: the prediction from its predecessor's
  // filtered estimate, updated by its measurements (Gauss-Newton on one state).
  Filtered filteredInsertion(const Filtered& previous, const Link& into,
                             const std::vector<FactorPtr>& measurements) const;
  void forgetOldHistory();

  // How the smoother moves a state: Euclidean (AHRS), or the strapdown manifold with attitude
  // counted kAttitudeRelinearizationWeight times in its distances (docs/models.md).
  StateManifold manifold_;
  std::unique_ptr<Smoother> smoother_;
  std::map<StateKey, Transition> transitions_;  // keyed by the later state's key
  std::map<StateKey, Filtered> filtered_;
};

}  // namespace canyon
