#include "solver/factors/non_holonomic_factor.h"

#include <stdexcept>

namespace canyon {

NonHolonomicFactor::NonHolonomicFactor(StateKey key, MatX axes, VecX velocities, double sigma)
    : Factor({key}, sqrtInformationFromSigmas(VecX::Constant(axes.rows(), sigma))),
      axes_(std::move(axes)),
      velocities_(std::move(velocities)) {
  if (axes_.cols() != 3 || axes_.rows() != velocities_.size() || axes_.rows() == 0)
    throw std::invalid_argument("non-holonomic constraint: one velocity per 3-vector axis needed");
}

void NonHolonomicFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                  std::vector<MatX>* jacobians) const {
  const VecX& x = *states[0];
  error = axes_ * x.segment<3>(StateLayout::kVelocity) - velocities_;
  if (jacobians) {
    MatX j = MatX::Zero(axes_.rows(), x.size());
    j.middleCols<3>(StateLayout::kVelocity) = axes_;
    *jacobians = {j};
  }
}

}  // namespace canyon
