#include "solver/estimation/self_tuning_mixture.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/factors/pseudorange_factor.h"

namespace canyon {
namespace {

std::shared_ptr<const std::vector<GaussianComponent>> unitCore() {
  static const auto core = std::make_shared<const std::vector<GaussianComponent>>(1, GaussianComponent{1.0, 0.0, 1.0});
  return core;
}

}  // namespace

SelfTuningMixture::SelfTuningMixture(const MixtureModelOptions& options) : options_(options) {
  error_model_.fill(unitCore());
}

RobustLoss SelfTuningMixture::lossFor(GnssSystem system) const {
  RobustLoss loss;
  loss.kind = LossKind::Mixture;
  loss.mixture = error_model_[static_cast<int>(system)];
  return loss;
}

const std::vector<GaussianComponent>& SelfTuningMixture::residualModel(GnssSystem system) const {
  return residual_model_[static_cast<int>(system)];
}

void SelfTuningMixture::setEpoch(GpsNanos time, const VecX& state, const std::vector<FactorPtr>& factors) {
  std::array<std::vector<double>, kNumSystems> residuals;
  VecX error;
  for (const FactorPtr& f : factors) {
    const auto* pr = dynamic_cast<const PseudorangeFactor*>(f.get());
    if (!pr) continue;
    pr->evaluate({&state}, error, nullptr);
    const double whitened = -(pr->sqrtInformation() * error)(0);
    if (std::isfinite(whitened)) residuals[static_cast<int>(pr->observation().system)].push_back(whitened);
  }
  for (int s = 0; s < kNumSystems; ++s) {
    if (!residuals[s].empty()) samples_[s][time] = std::move(residuals[s]);
    else samples_[s].erase(time);
  }
  GpsNanos newest = time;
  for (const auto& per_epoch : samples_)
    if (!per_epoch.empty()) newest = std::max(newest, per_epoch.rbegin()->first);
  const GpsNanos horizon = newest - fromSeconds(options_.fit_window_s);
  for (auto& per_epoch : samples_)
    while (!per_epoch.empty() && per_epoch.begin()->first < horizon) per_epoch.erase(per_epoch.begin());
}

void SelfTuningMixture::refit() {
  for (int s = 0; s < kNumSystems; ++s)
    if (!samples_[s].empty()) refit(s);
}

void SelfTuningMixture::refit(int system) {
  std::vector<double> x;
  for (const auto& [time, residuals] : samples_[system]) x.insert(x.end(), residuals.begin(), residuals.end());
  if (static_cast<int>(x.size()) < options_.min_samples) return;

  GaussianMixtureOptions o;
  o.max_iterations = options_.em_iterations;
  o.tolerance = 1e-6;
  o.min_sigma = options_.min_sigma;
  GaussianMixtureFit best;
  double best_bic = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= options_.max_components; ++k) {
    o.components = k;
    GaussianMixtureFit fit = fitGaussianMixture(x, o);
    const double bic = bayesianInformationCriterion(fit, false);
    if (bic < best_bic) {
      best_bic = bic;
      best = std::move(fit);
    }
  }
  if (best.components.empty()) return;
  // The core: least mean among the components with a share of at least core_min_share (the
  // components are sorted by mean; the largest share stands in when none has enough).
  const GaussianComponent* core = nullptr;
  for (const GaussianComponent& c : best.components)
    if (c.weight >= options_.core_min_share) { core = &c; break; }
  if (!core)
    core = &*std::max_element(best.components.begin(), best.components.end(),
                              [](const GaussianComponent& a, const GaussianComponent& b) { return a.weight < b.weight; });
  const double shift = core->mean;
  std::vector<GaussianComponent> residual_model, error_model;
  for (const GaussianComponent& c : best.components) {
    // Components below the core are kept with their offsets: a wide early-signal tail.
    residual_model.push_back({c.weight, c.mean - shift, c.sigma});
    error_model.push_back({c.weight, -(c.mean - shift), c.sigma});  // W e = -residual
  }
  residual_model_[system] = std::move(residual_model);
  error_model_[system] = std::make_shared<const std::vector<GaussianComponent>>(std::move(error_model));
}

}  // namespace canyon
