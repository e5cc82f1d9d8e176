#include "solver/factors/pseudorange_factor.h"

#include <cmath>

#include "solver/gnss/pseudorange_model.h"

namespace canyon {

PseudorangeFactor::PseudorangeFactor(StateKey key, const SatelliteObservation& obs, double variance,
                                     std::optional<AntennaOffset> offset)
    : Factor({key}, MatX::Constant(1, 1, 1.0 / std::sqrt(variance))), obs_(obs),
      corrected_(correctedPseudorange(obs)), offset_(offset) {}

void PseudorangeFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                 std::vector<MatX>* jacobians) const {
  const VecX& x = *states[0];
  const int clock = StateLayout::clockIndex(obs_.system);
  const RangePrediction p = predictRange(obs_.sat_position, antennaPosition(x, offset_));
  error.resize(1);
  error(0) = p.range + x(clock) - corrected_;
  if (jacobians) {
    MatX j = MatX::Zero(1, x.size());
    j.block<1, 3>(0, StateLayout::kPosition) = p.gradient.transpose();
    j(0, clock) = 1.0;
    if (offset_) j.block<1, 3>(0, offset_->attitude_index) = p.gradient.transpose() * antennaByAttitude(x, *offset_);
    *jacobians = {j};
  }
}

}  // namespace canyon
