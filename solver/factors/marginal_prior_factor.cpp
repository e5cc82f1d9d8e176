#include "solver/factors/marginal_prior_factor.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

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
                                         const VecX& gradient)
    : Factor(std::move(keys), upperSquareRoot(information, regularization_)), x0_(std::move(x0)) {
  offset_ = sqrt_information_.transpose().fullPivLu().solve(gradient);
}

void MarginalPriorFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                   std::vector<MatX>* jacobians) const {
  // error in x-space such that R * error = R (x - x0) + d.
  const int n = static_cast<int>(sqrt_information_.cols());
  VecX dx(n);
  int row = 0;
  for (size_t i = 0; i < x0_.size(); ++i) {
    dx.segment(row, x0_[i].size()) = *states[i] - x0_[i];
    row += static_cast<int>(x0_[i].size());
  }
  error = dx + sqrt_information_.fullPivLu().solve(offset_);
  if (jacobians) {
    jacobians->clear();
    row = 0;
    for (const VecX& x : x0_) {
      MatX j = MatX::Zero(n, x.size());
      j.block(row, 0, x.size(), x.size()).setIdentity();
      jacobians->push_back(j);
      row += static_cast<int>(x.size());
    }
  }
}

Linearization MarginalPriorFactor::linearize(const std::vector<const VecX*>& states) const {
  Linearization out;
  int col = 0;
  out.residual = offset_;
  for (size_t i = 0; i < x0_.size(); ++i) {
    const int d = static_cast<int>(x0_[i].size());
    const MatX block = sqrt_information_.middleCols(col, d);
    out.residual += block * (*states[i] - x0_[i]);
    out.jacobians.push_back(block);
    col += d;
  }
  out.whitened_norm = out.residual.norm();
  return out;
}

double MarginalPriorFactor::cost(const std::vector<const VecX*>& states) const {
  return 0.5 * linearize(states).residual.squaredNorm();
}

}  // namespace canyon
