#pragma once
// FGO-LC / FGO-TC on the reference window smoother (re-solved each epoch).
#include "solver/estimation/estimator.h"
#include "solver/estimation/window_smoother.h"

namespace canyon {

class FgoEstimator final : public Estimator {
 public:
  FgoEstimator(EstimatorKind kind, const EstimatorOptions& options);
  void setWindow(double seconds) override { smoother_.setWindow(seconds); }
  double window() const override { return smoother_.window(); }
  std::vector<StateEstimate> heldStates() const override;
  const WindowSmoother& smoother() const { return smoother_; }

 protected:
  void initializeState(StateKey key, GpsNanos time, const VecX& mean, const VecX& sigmas) override;
  void processEpoch(StateKey key, GpsNanos time, const std::optional<ProcessModel>& transition,
                    const std::vector<FactorPtr>& measurements, EpochResult& result) override;
  VecX newestState() const override { return smoother_.value(smoother_.newestKey()); }

 private:
  WindowSmoother smoother_;
};

}  // namespace canyon
