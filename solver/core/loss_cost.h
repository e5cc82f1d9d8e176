#pragma once
// A factor's cost under a loss other than its own: graduated non-convexity tests its steps on
// the widened loss it solves with, not on the factor's final one.
#include "solver/core/factor.h"

namespace canyon {

// The argument of a loss at a whitened residual: the signed error of a scalar factor for a
// mixture, else the norm.
double lossArgument(const RobustLoss& loss, const VecX& whitened);

// rho/2 of the factor's whitened residual at `states` under `loss`.
double costUnder(const Factor& factor, const std::vector<const VecX*>& states, const RobustLoss& loss);

}  // namespace canyon
