#include "solver/factors/marginal_prior_factor.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

namespace canyon {
namespace {

// R with R^T R = H for a symmetric positive semi-definite H. A rank-deficient H (a state nothing
// observed) gets the smallest eigenvalue floor that keeps the factor finite; the amount is kept.
MatX upperSquareRoot(const MatX& h, double& regularization) {
  const MatX sym = 0.5 * (h + h.transpose());
  Eigen::LLT<MatX> llt(sym);
  if (llt.info() == Eigen::Success) return llt.matrixU();
  Eigen::SelfAdjointEigenSolver<MatX> eig(sym);
  const double floor = std::max(1e-12, 1e-12 * eig.eigenvalues().cwiseAbs().maxCoeff());
  const VecX clamped = eig.eigenvalues().cwiseMax(floor);
  regularization = (clamped - eig.eigenvalues()).cwiseAbs().maxCoeff();
  return clamped.cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

MarginalPriorFactor::MarginalPriorFactor(std::vector<StateKey> keys, std::vector<VecX> x0, const MatX& information,
                                         const VecX& gradient, std::vector<StateManifold> manifolds)
    : Factor(std::move(keys), upperSquareRoot(information, regularization_)), x0_(std::move(x0)),
      manifolds_(std::move(manifolds)) {
  if (!manifolds_.empty() && manifolds_.size() != x0_.size())
    throw std::invalid_argument("marginal_prior: " + std::to_string(manifolds_.size()) + " manifolds for " +
                                std::to_string(x0_.size()) + " states");
  offset_ = sqrt_information_.transpose().fullPivLu().solve(gradient);
}

void MarginalPriorFactor::tangent(size_t i, const VecX& x, Eigen::Ref<VecX> out, MatX* jacobian) const {
  if (manifolds_.empty() || manifolds_[i].euclidean()) {
    out = x - x0_[i];
    if (jacobian) *jacobian = MatX();
    return;
  }
  out = manifolds_[i].localCoordinates(x0_[i], x);
  if (jacobian) *jacobian = manifolds_[i].localCoordinatesJacobian(x0_[i], x);
}

void MarginalPriorFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                   std::vector<MatX>* jacobians) const {
  // error in x-space such that R * error = R (x - x0) + d.
  const int n = static_cast<int>(sqrt_information_.cols());
  VecX dx(n);
  int row = 0;
  if (jacobians) jacobians->clear();
  for (size_t i = 0; i < x0_.size(); ++i) {
    const int d = static_cast<int>(x0_[i].size());
    MatX tangent_jacobian;
    tangent(i, *states[i], dx.segment(row, d), jacobians ? &tangent_jacobian : nullptr);
    if (jacobians) {
      MatX j = MatX::Zero(n, d);
      if (tangent_jacobian.size() == 0) j.block(row, 0, d, d).setIdentity();
      else j.block(row, 0, d, d) = tangent_jacobian;
      jacobians->push_back(j);
    }
    row += d;
  }
  error = dx + sqrt_information_.fullPivLu().solve(offset_);
}

Linearization MarginalPriorFactor::linearize(const std::vector<const VecX*>& states) const {
  Linearization out;
  int col = 0;
  out.residual = offset_;
  VecX dx;
  MatX tangent_jacobian;
  for (size_t i = 0; i < x0_.size(); ++i) {
    const int d = static_cast<int>(x0_[i].size());
    const MatX block = sqrt_information_.middleCols(col, d);
    dx.resize(d);
    tangent(i, *states[i], dx, &tangent_jacobian);
    out.residual += block * dx;
    out.jacobians.push_back(tangent_jacobian.size() == 0 ? block : MatX(block * tangent_jacobian));
    col += d;
  }
  out.whitened_norm = out.residual.norm();
  return out;
}

double MarginalPriorFactor::cost(const std::vector<const VecX*>& states) const {
  return 0.5 * linearize(states).residual.squaredNorm();
}

}  // namespace canyon
