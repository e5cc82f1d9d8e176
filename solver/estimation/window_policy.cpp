#include "solver/estimation/window_policy.h"

#include "solver/estimation/fgo_estimator.h"

namespace canyon {

void WindowPolicy::setFixed(Window window) {
  fixed_ = window;
  adaptive_.reset();
}

void WindowPolicy::setAdaptive(const AdaptiveWindowOptions& bounds) { adaptive_.emplace(bounds); }

void WindowPolicy::restart() {
  if (adaptive_) adaptive_.emplace(adaptive_->options());
}

std::optional<AdaptiveWindowOptions> WindowPolicy::adaptiveBounds() const {
  if (!adaptive_) return std::nullopt;
  return adaptive_->options();
}

void WindowPolicy::applyTo(Estimator& estimator) const {
  if (FgoEstimator* fgo = FgoEstimator::asFactorGraph(&estimator)) fgo->setWindow(window());
}

void WindowPolicy::afterEpoch(const EpochResult& epoch, Estimator& estimator) {
  if (!adaptive_) return;
  adaptive_->addEpoch(epoch);
  applyTo(estimator);
}

}  // namespace canyon
