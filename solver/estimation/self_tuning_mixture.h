#pragma once
// The self-tuning pseudorange error model (docs/models.md, "Self-tuning error model"): per
// constellation, a Gaussian mixture over the whitened pseudorange residuals (measured minus
// predicted, in sigma units) of the last fit_window_s, refitted by EM after every epoch with the
// number of components chosen by BIC. New pseudorange factors take the newest fit as a
// max-mixture loss; factors already in the window keep the model they were made with, so a refit
// never forces the smoother to start over.
//
// The receiver clock absorbs any common offset of the residuals, so the mixture's absolute place
// is not observable. It is fixed by the one assumption that holds for any receiver: reflections
// only lengthen a path. The core is the component of least mean among those holding at least
// core_min_share of the samples; its mean is moved to zero and the others keep their offsets from
// it (delays, positive).
#include <array>
#include <map>
#include <memory>
#include <vector>

#include "solver/core/estimator_options.h"
#include "solver/core/factor.h"
#include "solver/gnss/system.h"
#include "solver/time.h"

namespace canyon {

class SelfTuningMixture {
 public:
  explicit SelfTuningMixture(const MixtureModelOptions& options);

  // The loss for a new pseudorange factor of this constellation: the newest fit, or a single
  // N(0, 1) core (the Gaussian model) until min_samples residuals are in.
  RobustLoss lossFor(GnssSystem system) const;
  // The residuals of one epoch's pseudorange factors at the estimate `state` (factors other than
  // pseudoranges are ignored), replacing those held for that epoch. Residuals older than fit_window_s before
  // the newest epoch are dropped.
  void setEpoch(GpsNanos time, const VecX& state, const std::vector<FactorPtr>& factors);
  // Refits every constellation with residuals (after the epochs of an update are set).
  void refit();

  // The newest fit of a constellation over the whitened residual (core at zero), empty before any.
  const std::vector<GaussianComponent>& residualModel(GnssSystem system) const;

 private:
  void refit(int system);

  MixtureModelOptions options_;
  // Per constellation and epoch: whitened residuals, measured minus predicted.
  std::array<std::map<GpsNanos, std::vector<double>>, kNumSystems> samples_;
  std::array<std::vector<GaussianComponent>, kNumSystems> residual_model_;
  std::array<std::shared_ptr<const std::vector<GaussianComponent>>, kNumSystems> error_model_;  // over W e
};

}  // namespace canyon
