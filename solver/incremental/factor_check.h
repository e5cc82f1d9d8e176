#pragma once
// The checks a factor passes before it enters the incremental smoother, so that invalid input is
// refused at the door with a reason instead of poisoning the factorisation: a finite, non-zero
// square-root information (a zero or negative variance gives an infinite or NaN one, an infinite
// variance a zero row), a sane robust loss, and a finite error and Jacobians of the right shapes
// at the given states. Throws std::invalid_argument("<type> factor on state <key>: <reason>").
#include <vector>

#include "solver/core/factor.h"

namespace canyon {

void checkFactor(const Factor& factor, const std::vector<const VecX*>& states);

}  // namespace canyon
