#pragma once
// Extended Kalman filter (the paper's Section III A-B): predict with the ProcessModel, update with
// measurement factors linearised once at the predicted state. Markov: only the mean and covariance
// of the current state are kept. The measurement models are the same Factor objects the smoother
// uses, so EKF and FGO differ only in how they solve.
#include <vector>

#include "solver/core/estimator_options.h"
#include "solver/core/factor.h"
#include "solver/core/process_model.h"

namespace canyon {

struct EkfUpdateSummary {
  int measurements = 0;   // scalar rows used
  double innovation_chi2 = 0;  // r^T S^-1 r with whitened innovations
  int excluded = 0;       // measurements left out by the consistency check
  bool ok = false;
};

class Ekf {
 public:
  void initialize(const VecX& mean, const MatX& covariance);
  bool initialized() const { return mean_.size() > 0; }
  void predict(const ProcessModel& model);
  // Factors must each refer to one state (the current one); they are linearised at the current mean.
  // With the check enabled, measurements whose innovations fail it are excluded first.
  EkfUpdateSummary update(const std::vector<FactorPtr>& measurements, const ConsistencyCheck& check = {});

  const VecX& mean() const { return mean_; }
  const MatX& covariance() const { return covariance_; }

 private:
  VecX mean_;
  MatX covariance_;
};

}  // namespace canyon
