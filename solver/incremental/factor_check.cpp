#include "solver/incremental/factor_check.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace canyon {

void checkFactor(const Factor& factor, const std::vector<const VecX*>& states) {
  // The message is built only when a check fails: this runs for every factor added.
  auto fail = [&](const std::string& why) {
    const std::string where = std::string(factor.type()) + " factor on state " +
                              (factor.keys().empty() ? std::string("(none)") : std::to_string(factor.keys().front()));
    throw std::invalid_argument(where + ": " + why);
  };
  if (factor.keys().empty()) fail("it has no keys");
  if (states.size() != factor.keys().size()) fail("it has " + std::to_string(factor.keys().size()) + " keys but " +
                                                  std::to_string(states.size()) + " states were given");
  const MatX& w = factor.sqrtInformation();
  if (w.rows() < 1 || w.cols() < 1) fail("its square-root information is empty");
  if (!w.allFinite()) fail("its square-root information is not finite (a zero, negative or NaN variance)");
  for (int i = 0; i < w.rows(); ++i)
    if ((w.row(i).array() == 0.0).all()) fail("row " + std::to_string(i) + " of its square-root information is zero (an infinite variance)");
  const RobustLoss& loss = factor.loss();
  if (loss.kind != LossKind::None && !(std::isfinite(loss.scale) && loss.scale > 0))
    fail("its robust loss scale must be finite and positive");
  if (loss.kind == LossKind::Mixture) {
    if (!loss.mixture || loss.mixture->empty()) fail("its mixture loss has no components");
    for (const GaussianComponent& c : *loss.mixture)
      if (!(c.weight > 0 && std::isfinite(c.weight)) || !std::isfinite(c.mean) || !(c.sigma > 0 && std::isfinite(c.sigma)))
        fail("a component of its mixture loss has a weight or sigma not finite and > 0, or a non-finite mean");
  }

  VecX error;
  std::vector<MatX> jacobians;
  factor.evaluate(states, error, &jacobians);
  if (error.size() != w.cols()) fail("its error has " + std::to_string(error.size()) + " rows, its information " +
                                     std::to_string(w.cols()) + " columns");
  if (!error.allFinite()) fail("its error is not finite at the current estimate (NaN or infinite input)");
  if (jacobians.size() != states.size()) fail("it returned " + std::to_string(jacobians.size()) + " Jacobian blocks");
  for (size_t k = 0; k < jacobians.size(); ++k) {
    const MatX& j = jacobians[k];
    if (j.rows() != error.size() || j.cols() != states[k]->size())
      fail("Jacobian block " + std::to_string(k) + " is " + std::to_string(j.rows()) + "x" + std::to_string(j.cols()) +
           ", expected " + std::to_string(error.size()) + "x" + std::to_string(states[k]->size()));
    if (!j.allFinite()) fail("Jacobian block " + std::to_string(k) + " is not finite");
  }
}

}  // namespace canyon
