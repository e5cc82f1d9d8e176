#include "solver/incremental/regularization_factor.h"

#include <stdexcept>

namespace canyon {

RegularizationFactor::RegularizationFactor(std::vector<StateKey> keys, VecX x0, MatX sqrt_information,
                                           std::vector<StateManifold> manifolds)
    : Factor(std::move(keys), std::move(sqrt_information)), x0_(std::move(x0)), manifolds_(std::move(manifolds)) {
  if (!manifolds_.empty() && manifolds_.size() != keys_.size())
    throw std::invalid_argument("regularization: one manifold per key is needed");
}

void RegularizationFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                    std::vector<MatX>* jacobians) const {
  auto curved = [&](size_t i) { return !manifolds_.empty() && !manifolds_[i].euclidean(); };
  error.resize(x0_.size());
  long row = 0;
  for (size_t i = 0; i < states.size(); ++i) {
    const VecX& s = *states[i];
    if (curved(i)) error.segment(row, s.size()) = manifolds_[i].localCoordinates(x0_.segment(row, s.size()), s);
    else error.segment(row, s.size()) = s - x0_.segment(row, s.size());
    row += s.size();
  }
  if (jacobians) {
    jacobians->clear();
    row = 0;
    for (size_t i = 0; i < states.size(); ++i) {
      const VecX& s = *states[i];
      MatX j = MatX::Zero(x0_.size(), s.size());
      if (curved(i)) j.block(row, 0, s.size(), s.size()) = manifolds_[i].localCoordinatesJacobian(x0_.segment(row, s.size()), s);
      else j.block(row, 0, s.size(), s.size()).setIdentity();
      jacobians->push_back(std::move(j));
      row += s.size();
    }
  }
}

}  // namespace canyon
