#include "solver/core/loss_cost.h"

namespace canyon {

double lossArgument(const RobustLoss& loss, const VecX& whitened) {
  return loss.kind == LossKind::Mixture && whitened.size() == 1 ? whitened(0) : whitened.norm();
}

double costUnder(const Factor& factor, const std::vector<const VecX*>& states, const RobustLoss& loss) {
  VecX error;
  factor.evaluate(states, error, nullptr);
  return loss.cost(lossArgument(loss, factor.sqrtInformation() * error));
}

}  // namespace canyon
