#include "solver/core/factor.h"

#include "solver/core/loss_cost.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <stdexcept>
#include <string>

#include "solver/core/state_manifold.h"

namespace canyon {

Factor::Factor(std::vector<StateKey> keys, MatX sqrt_information)
    : keys_(std::move(keys)), sqrt_information_(std::move(sqrt_information)) {}

void Factor::setLoss(const RobustLoss& loss) {
  if (loss.kind == LossKind::Mixture) {
    if (!loss.mixture || loss.mixture->empty())
      throw std::invalid_argument(std::string(type()) + " factor: a mixture loss needs at least one component");
    if (residualDimension() != 1)
      throw std::invalid_argument(std::string(type()) + " factor: a mixture loss needs a scalar residual, not " +
                                  std::to_string(residualDimension()) + " rows");
  }
  loss_ = loss;
}

namespace {
void applyWeighting(const MatX& sqrt_information, const RobustWeighting& w, VecX& whitened, Linearization& out) {
  out.whitened_norm = whitened.norm();
  out.weight = w.weight;
  out.offset = w.offset;
  const double sw = std::sqrt(w.weight);
  if (w.offset != 0.0) whitened.array() -= w.offset;
  out.residual = sw * whitened;
  for (MatX& j : out.jacobians) j = sw * (sqrt_information * j);
}
}  // namespace

Linearization Factor::linearize(const std::vector<const VecX*>& states) const {
  Linearization out;
  VecX error;
  evaluate(states, error, &out.jacobians);
  VecX whitened = sqrt_information_ * error;
  applyWeighting(sqrt_information_, loss_.weighting(lossArgument(loss_, whitened)), whitened, out);
  return out;
}

Linearization Factor::linearizeWith(const std::vector<const VecX*>& states, const RobustWeighting& weighting) const {
  Linearization out;
  VecX error;
  evaluate(states, error, &out.jacobians);
  VecX whitened = sqrt_information_ * error;
  applyWeighting(sqrt_information_, weighting, whitened, out);
  return out;
}

RobustWeighting Factor::robustWeighting(const std::vector<const VecX*>& states, const RobustLoss* loss) const {
  const RobustLoss& l = loss ? *loss : loss_;
  if (l.kind == LossKind::None) return {};
  VecX error;
  evaluate(states, error, nullptr);
  const VecX whitened = sqrt_information_ * error;
  return l.weighting(lossArgument(l, whitened));
}

double Factor::cost(const std::vector<const VecX*>& states) const {
  VecX error;
  evaluate(states, error, nullptr);
  return loss_.cost(lossArgument(loss_, sqrt_information_ * error));
}

MatX sqrtInformationFromCovariance(const MatX& covariance) {
  // Checked before inverting: a zero or singular covariance inverts to infinities, which the
  // factorisation of the inverse does not always notice.
  if (!covariance.allFinite() || Eigen::LLT<MatX>(covariance).info() != Eigen::Success)
    throw std::invalid_argument("covariance is not symmetric positive definite");
  Eigen::LLT<MatX> llt(covariance.inverse());
  if (llt.info() != Eigen::Success || !MatX(llt.matrixU()).allFinite())
    throw std::invalid_argument("covariance is not symmetric positive definite");
  return llt.matrixU();
}

MatX sqrtInformationFromSigmas(const VecX& sigmas) {
  if (!sigmas.allFinite() || (sigmas.array() <= 0).any())
    throw std::invalid_argument("noise sigmas must be finite and positive");
  return sigmas.cwiseInverse().asDiagonal();
}

std::vector<MatX> numericalJacobians(const Factor& f, const std::vector<const VecX*>& states, double step) {
  return numericalJacobians(f, states, std::vector<StateManifold>(states.size()), step);
}

}  // namespace canyon
