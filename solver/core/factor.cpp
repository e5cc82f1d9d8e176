#include "solver/core/factor.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <stdexcept>

#include "solver/core/state_manifold.h"

namespace canyon {

Factor::Factor(std::vector<StateKey> keys, MatX sqrt_information)
    : keys_(std::move(keys)), sqrt_information_(std::move(sqrt_information)) {}

Linearization Factor::linearize(const std::vector<const VecX*>& states) const {
  Linearization out;
  VecX error;
  evaluate(states, error, &out.jacobians);
  VecX whitened = sqrt_information_ * error;
  out.whitened_norm = whitened.norm();
  out.weight = loss_.weight(out.whitened_norm);
  const double sw = std::sqrt(out.weight);
  out.residual = sw * whitened;
  for (MatX& j : out.jacobians) j = sw * (sqrt_information_ * j);
  return out;
}

double Factor::cost(const std::vector<const VecX*>& states) const {
  VecX error;
  evaluate(states, error, nullptr);
  return loss_.cost((sqrt_information_ * error).norm());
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
