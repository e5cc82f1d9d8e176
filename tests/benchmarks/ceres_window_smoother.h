#pragma once
// The peer the incremental smoother is measured against: a sliding-window smoother that re-solves
// its whole window with Ceres 2.1 at every update, the way OB_GINS, GraphGNSSLib and libRSF do,
// on the identical problem: the very same canyon factors, each wrapped in a Ceres cost function
// that evaluates its whitened residual and Jacobians, and the same exact marginalisation of the
// oldest state into a linear prior (Schur complement at the current estimate, as the reference
// smoother makes it). Only what the benchmark needs: a fixed window, no history to grow back into,
// no covariances.
#include <map>
#include <memory>
#include <vector>

#include "solver/core/smoother.h"

namespace canyon::bench {

struct CeresPeerOptions {
  Window window = Window::batch();
  int max_iterations = 10;        // as the reference smoother
  double parameter_tolerance = 1e-12;  // relative step: with ECEF-sized states (6e6 m) about 6 um
  double function_tolerance = 1e-12;
};

class CeresWindowSmoother final : public Smoother {
 public:
  explicit CeresWindowSmoother(CeresPeerOptions options);
  ~CeresWindowSmoother() override;

  // Euclidean states only (the peer adds Ceres' parameters as plain vectors): a manifold with
  // rotation blocks throws std::invalid_argument.
  void addState(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold = {}) override;
  void addFactor(FactorPtr factor) override;
  SmootherSummary update() override;
  bool isActive(StateKey key) const override { return states_.count(key) > 0; }
  const VecX& value(StateKey key) const override { return states_.at(key).value; }
  const StateManifold& manifold(StateKey) const override { return euclidean_; }
  GpsNanos time(StateKey key) const override { return states_.at(key).time; }
  std::vector<StateKey> activeKeys() const override;
  StateKey newestKey() const override { return states_.rbegin()->first; }
  bool empty() const override { return states_.empty(); }
  size_t activeFactorCount() const override { return factors_.size(); }
  // Not provided by the peer: throws std::logic_error.
  MatX marginalCovariance(StateKey key) const override;
  std::vector<DepartedState> takeDeparted() override;

 private:
  struct Slot {
    GpsNanos time;
    VecX value;  // Ceres works on this storage in place
  };
  struct Entry;  // a factor and its Ceres cost function
  void marginalizeOldest();

  CeresPeerOptions options_;
  std::map<StateKey, Slot> states_;
  std::vector<std::unique_ptr<Entry>> factors_;
  std::vector<DepartedState> departed_;
  StateManifold euclidean_;
};

}  // namespace canyon::bench
