#pragma once
// The reference factor-graph smoother: every update re-solves the whole window from scratch with
// Levenberg-Marquardt (or Gauss-Newton) on SuiteSparse, relinearising every factor at every
// iteration. States older than the window are marginalised exactly (Schur complement) into a
// MarginalPriorFactor on the states that stay. Each marginalisation is kept (the consumed factors,
// the state and the prior it made) for `retention_s` so that a larger window can be restored.
// This is the smoother the incremental solver is held against: simple and obviously right.
// Each step is solved on the states' tangents and applied by retraction (core/smoother.h).
#include <deque>
#include <limits>
#include <map>
#include <vector>

#include "solver/core/estimator_options.h"
#include "solver/core/factor.h"
#include "solver/core/smoother.h"
#include "solver/time.h"

namespace canyon {

class WindowSmoother final : public Smoother {
 public:
  explicit WindowSmoother(SmootherOptions options, double retention_s = std::numeric_limits<double>::infinity());

  // States must be added with increasing keys and non-decreasing times.
  void addState(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold = {}) override;
  // Every key of the factor must be an active state; throws std::invalid_argument otherwise.
  void addFactor(FactorPtr factor) override;
  // A state strictly between the oldest and newest active states (see Smoother::insertState).
  void insertState(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold = {}) override;
  void removeFactor(const FactorPtr& factor) override;
  // Applies the window (marginalising or restoring states), then optimises the active states.
  SmootherSummary update() override;

  void setMaxIterations(int n) { options_.max_iterations = n; }

  bool isActive(StateKey key) const override { return states_.count(key) > 0; }
  const VecX& value(StateKey key) const override { return states_.at(key).value; }
  const StateManifold& manifold(StateKey key) const override { return states_.at(key).manifold; }
  GpsNanos time(StateKey key) const override { return states_.at(key).time; }
  std::vector<StateKey> activeKeys() const override;
  StateKey newestKey() const override { return states_.rbegin()->first; }
  bool empty() const override { return states_.empty(); }
  size_t activeFactorCount() const override { return factors_.size(); }
  size_t retainedMarginalizations() const { return history_.size(); }
  // Marginal covariance of one active state from the window's information at the current estimate.
  MatX marginalCovariance(StateKey key) const override;
  // States that left the window since the last call, oldest first.
  std::vector<DepartedState> takeDeparted() override;

  // Total cost of the active factors at the current estimate.
  double cost() const;

 private:
  struct Slot { GpsNanos time; VecX value; StateManifold manifold; };
  // A new state's slot; throws std::invalid_argument when the value is not finite or the manifold does not fit it.
  static Slot makeSlot(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold);
  struct Marginalization {
    StateKey key;
    Slot slot;
    std::vector<FactorPtr> consumed;  // the factors that touched the state
    FactorPtr prior;                  // the marginal prior they became
  };

  void applyWindow(SmootherSummary& summary);
  void marginalizeOldest();
  void restoreNewestMarginalization();
  void dropExpiredHistory();
  std::vector<const VecX*> statesOf(const Factor& f, const std::map<StateKey, Slot>& states) const;
  // The factor's linearisation at the current estimate: fresh, or the cached one moved along its
  // Jacobians when no state of the factor left relinearize_threshold (relinearize_every_iteration off).
  Linearization linearizeFactor(const FactorPtr& f);
  double costAt(const std::map<StateKey, Slot>& states) const;
  // One step of graduated non-convexity: every widened loss narrows by gnc_step.
  void narrowWidenedLosses();

  SmootherTuning options_;  // the window is the Smoother base's
  double retention_s_;
  std::map<StateKey, Slot> states_;
  std::vector<FactorPtr> factors_;
  std::deque<Marginalization> history_;
  std::vector<DepartedState> departed_;
  struct CachedLinearization { Linearization lin; std::vector<VecX> point; };
  std::map<const Factor*, CachedLinearization> linearizations_;
  std::map<const Factor*, double> widening_;  // graduated non-convexity: robust losses still widened
};

}  // namespace canyon
