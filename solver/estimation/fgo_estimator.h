#pragma once
// FGO-LC / FGO-TC on a factor-graph smoother (the reference re-solve, or the incremental one).
#include "solver/estimation/estimator.h"
#include <memory>

#include "solver/estimation/smoother.h"

namespace canyon {

class FgoEstimator final : public Estimator {
 public:
  FgoEstimator(EstimatorKind kind, const EstimatorOptions& options);
  void setWindow(double seconds) override { smoother_->setWindow(seconds); }
  double window() const override { return smoother_->window(); }
  std::vector<StateEstimate> heldStates() const override;
  const Smoother& smoother() const { return *smoother_; }

 protected:
  void initializeState(StateKey key, GpsNanos time, const VecX& mean, const VecX& sigmas) override;
  void processEpoch(StateKey key, GpsNanos time, const std::optional<ProcessModel>& transition,
                    const std::vector<FactorPtr>& measurements, EpochResult& result) override;
  VecX newestState() const override { return smoother_->value(smoother_->newestKey()); }

 private:
  std::unique_ptr<Smoother> smoother_;
};

}  // namespace canyon
