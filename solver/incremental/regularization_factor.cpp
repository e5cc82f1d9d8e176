#include "solver/incremental/regularization_factor.h"

namespace canyon {

RegularizationFactor::RegularizationFactor(std::vector<StateKey> keys, VecX x0, MatX sqrt_information)
    : Factor(std::move(keys), std::move(sqrt_information)), x0_(std::move(x0)) {}

void RegularizationFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                    std::vector<MatX>* jacobians) const {
  error.resize(x0_.size());
  long row = 0;
  for (const VecX* s : states) {
    error.segment(row, s->size()) = *s - x0_.segment(row, s->size());
    row += s->size();
  }
  if (jacobians) {
    jacobians->clear();
    row = 0;
    for (const VecX* s : states) {
      MatX j = MatX::Zero(x0_.size(), s->size());
      j.block(row, 0, s->size(), s->size()).setIdentity();
      jacobians->push_back(std::move(j));
      row += s->size();
    }
  }
}

}  // namespace canyon
