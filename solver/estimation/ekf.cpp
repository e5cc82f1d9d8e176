#include "solver/estimation/ekf.h"

#include <Eigen/Cholesky>
#include <stdexcept>

namespace canyon {

void Ekf::initialize(const VecX& mean, const MatX& covariance) {
  mean_ = mean;
  covariance_ = covariance;
}

void Ekf::predict(const ProcessModel& model) {
  mean_ = model.F * mean_ + model.u;
  covariance_ = model.F * covariance_ * model.F.transpose();
  covariance_.diagonal() += model.sigmas.array().square().matrix();
}

EkfUpdateSummary Ekf::update(const std::vector<FactorPtr>& measurements) {
  EkfUpdateSummary summary;
  int rows = 0;
  for (const FactorPtr& f : measurements) {
    if (f->keys().size() != 1) throw std::invalid_argument("EKF measurement factors must touch one state");
    rows += f->residualDimension();
  }
  if (rows == 0) { summary.ok = true; return summary; }
  const int n = static_cast<int>(mean_.size());
  MatX h(rows, n);
  VecX r(rows);
  int row = 0;
  for (const FactorPtr& f : measurements) {
    const Linearization lin = f->linearize({&mean_});
    const int m = f->residualDimension();
    h.middleRows(row, m) = lin.jacobians[0];
    r.segment(row, m) = lin.residual;
    row += m;
  }
  // Whitened measurements: R = I. Innovation is -r (residual is prediction minus measurement).
  const MatX ph = covariance_ * h.transpose();
  MatX s = h * ph;
  s.diagonal().array() += 1.0;
  const Eigen::LLT<MatX> llt(s);
  if (llt.info() != Eigen::Success) return summary;
  const MatX k = llt.solve(ph.transpose()).transpose();
  mean_ -= k * r;
  // Joseph form keeps the covariance symmetric positive definite.
  const MatX ikh = MatX::Identity(n, n) - k * h;
  covariance_ = ikh * covariance_ * ikh.transpose() + k * k.transpose();
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
  summary.measurements = rows;
  summary.innovation_chi2 = r.dot(llt.solve(r));
  summary.ok = mean_.allFinite();
  return summary;
}

}  // namespace canyon
