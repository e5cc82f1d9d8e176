#pragma once
// Robust error models applied to a factor's whitened residual (in sigma units), solved by
// iteratively reweighted least squares: the factor's weight w scales its information.
//
// Huber and Cauchy act on the norm s of the whitened residual. A max-mixture (Mixture) acts on the
// signed whitened error e of a scalar factor: of the Gaussian components (weight, mean, sigma in
// sigma units) it takes the most likely at e, whose mean is subtracted (offset) and whose 1/sigma^2
// is the weight, so a component change re-enters the factor the way a weight change does.
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solver/core/gaussian_mixture.h"

namespace canyon {

enum class LossKind { None, Huber, Cauchy, Mixture };

// What a loss does to one whitened residual: r' = sqrt(weight) (r - offset).
struct RobustWeighting {
  double weight = 1.0;
  double offset = 0.0;  // the selected component's mean (Mixture); 0 for the other losses
  bool operator==(const RobustWeighting& o) const { return weight == o.weight && offset == o.offset; }
};

struct RobustLoss {
  LossKind kind = LossKind::None;
  double scale = 1.345;  // in sigma units; 1.345 is Huber's 95%-efficiency constant
  // Mixture only: the components over the whitened error, sorted as fitted (never empty).
  std::shared_ptr<const std::vector<GaussianComponent>> mixture;

  // IRLS weight at whitened residual norm s (Mixture: at signed error s).
  double weight(double s) const { return weighting(s).weight; }
  // rho/2, the cost this loss assigns to a whitened residual of norm s (Mixture: signed error s):
  // s^2/2 without a loss; a max-mixture's negative log-likelihood, shifted to be 0 at its best.
  double cost(double s) const;
  // Weight and offset at the whitened residual: its norm, or for a Mixture the signed scalar error.
  RobustWeighting weighting(double s) const;
  // The same loss with its scale (Mixture: every component's sigma) multiplied by factor, for
  // graduated non-convexity: a wide loss first, narrowed towards this one.
  RobustLoss widened(double factor) const;
};

std::string_view lossName(LossKind k);
std::optional<LossKind> parseLossKind(std::string_view name);

}  // namespace canyon
