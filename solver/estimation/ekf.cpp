#include "solver/estimation/ekf.h"

#include <Eigen/Cholesky>
#include <stdexcept>

#include "solver/core/chi_square.h"
#include "solver/ins/so3.h"

namespace canyon {
namespace {

// The measurements of one update, linearised at the predicted mean: whitened, so R = I.
struct Rows {
  MatX h;
  VecX r;
  std::vector<int> begin;  // first row of each kept factor
  std::vector<int> size;
};

Rows stack(const std::vector<FactorPtr>& measurements, const std::vector<bool>& kept, const VecX& mean) {
  Rows out;
  int rows = 0;
  for (size_t i = 0; i < measurements.size(); ++i)
    if (kept[i]) rows += measurements[i]->residualDimension();
  out.h.resize(rows, mean.size());
  out.r.resize(rows);
  int row = 0;
  for (size_t i = 0; i < measurements.size(); ++i) {
    if (!kept[i]) continue;
    const Linearization lin = measurements[i]->linearize({&mean});
    const int m = measurements[i]->residualDimension();
    out.h.middleRows(row, m) = lin.jacobians[0];
    out.r.segment(row, m) = lin.residual;
    out.begin.push_back(row);
    out.size.push_back(m);
    row += m;
  }
  return out;
}

// Excludes, one at a time, the measurement with the largest normalised residual while the
// innovations fail the chi-square test (RAIM-style). The residual of measurement i after the
// update is (S^-1 r)_i with covariance (S^-1)_ii (Baarda's w-test): unlike r_i / sqrt(S_ii) it
// does not smear one outlier over the satellites whose geometry it shares (the clock above all).
// Returns how many were excluded.
int excludeInconsistent(const std::vector<FactorPtr>& measurements, const VecX& mean, const MatX& covariance,
                        const ConsistencyCheck& check, std::vector<bool>& kept) {
  int excluded = 0;
  int remaining = static_cast<int>(measurements.size());
  while (excluded < check.max_exclusions && remaining > check.min_remaining) {
    const Rows rows = stack(measurements, kept, mean);
    MatX s = rows.h * covariance * rows.h.transpose();
    s.diagonal().array() += 1.0;
    const Eigen::LDLT<MatX> ldlt(s);
    if (ldlt.info() != Eigen::Success) break;
    const VecX weighted = ldlt.solve(rows.r);
    if (rows.r.dot(weighted) <= chiSquareUpperQuantile(static_cast<int>(rows.r.size()), check.false_alarm)) break;
    const MatX s_inverse = ldlt.solve(MatX::Identity(s.rows(), s.cols()));
    double worst = -1;
    size_t worst_index = 0, k = 0;
    for (size_t i = 0; i < measurements.size(); ++i) {
      if (!kept[i]) continue;
      const int b = rows.begin[k], m = rows.size[k];
      ++k;
      const VecX wi = weighted.segment(b, m);
      // A reflection only lengthens a path: a scalar measurement longer than predicted (W e < 0,
      // so (S^-1 r) < 0) is a candidate, a shorter one is not what NLOS does.
      if (m == 1 && wi(0) >= 0) continue;
      const double t = wi.dot(s_inverse.block(b, b, m, m).ldlt().solve(wi)) / m;
      if (t > worst) {
        worst = t;
        worst_index = i;
      }
    }
    if (worst < 0) break;  // no candidate
    kept[worst_index] = false;
    --remaining;
    ++excluded;
  }
  return excluded;
}

}  // namespace

void Ekf::initialize(const VecX& mean, const MatX& covariance) {
  mean_ = mean;
  covariance_ = covariance;
}

void Ekf::predict(const ProcessModel& model) {
  mean_ = model.F * mean_ + model.u;
  covariance_ = model.F * covariance_ * model.F.transpose();
  covariance_.diagonal() += model.sigmas.array().square().matrix();
}

EkfUpdateSummary Ekf::update(const std::vector<FactorPtr>& measurements, const ConsistencyCheck& check) {
  EkfUpdateSummary summary;
  for (const FactorPtr& f : measurements)
    if (f->keys().size() != 1) throw std::invalid_argument("EKF measurement factors must touch one state");
  std::vector<bool> kept(measurements.size(), true);
  if (check.enabled) summary.excluded = excludeInconsistent(measurements, mean_, covariance_, check, kept);
  const Rows rows = stack(measurements, kept, mean_);
  if (rows.r.size() == 0) { summary.ok = true; return summary; }
  const int n = static_cast<int>(mean_.size());
  const MatX& h = rows.h;
  const VecX& r = rows.r;
  // Whitened measurements: R = I. Innovation is -r (residual is prediction minus measurement).
  const MatX ph = covariance_ * h.transpose();
  MatX s = h * ph;
  s.diagonal().array() += 1.0;
  const Eigen::LLT<MatX> llt(s);
  if (llt.info() != Eigen::Success) return summary;
  const MatX k = llt.solve(ph.transpose()).transpose();
  const VecX dx = -(k * r);
  if (manifold_.euclidean()) mean_ += dx;
  else manifold_.retract(mean_, dx);
  // Joseph form keeps the covariance symmetric positive definite.
  const MatX ikh = MatX::Identity(n, n) - k * h;
  covariance_ = ikh * covariance_ * ikh.transpose() + k * k.transpose();
  if (!manifold_.euclidean()) {
    // The attitude error was about the old mean; about R Exp(dphi) it is Jr(dphi) times it.
    MatX reset = MatX::Identity(n, n);
    for (int o : manifold_.rotationOffsets()) reset.block<3, 3>(o, o) = ins::rightJacobian(dx.segment<3>(o));
    covariance_ = reset * covariance_ * reset.transpose();
  }
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
  summary.measurements = static_cast<int>(r.size());
  summary.innovation_chi2 = r.dot(llt.solve(r));
  summary.ok = mean_.allFinite();
  return summary;
}

}  // namespace canyon
