#pragma once
// What eliminating one state leaves behind: the factors that touch it, linearised, are summed into
// a dense information matrix over [state, the other states they reach]; the Schur complement onto
// the others (and its gradient) becomes a MarginalPriorFactor expressed at the points where those
// rows were linearised. This is exactly the part of the factor that remains when the state is
// eliminated first, so the explicit prior and the factor that stays agree.
#include <functional>
#include <vector>

#include "solver/core/factor.h"
#include "solver/core/state_manifold.h"

namespace canyon {

struct ConsumedRows {
  const std::vector<StateKey>* keys;
  const Linearization* lin;
};

// nullptr when the rows reach no other state. `point(key)` gives each other state's
// linearisation point and `manifold(key)` its manifold, on whose tangent the rows were formed
// (none given: all Euclidean).
FactorPtr schurMarginal(StateKey eliminated, const std::vector<ConsumedRows>& rows,
                        const std::function<const VecX&(StateKey)>& point,
                        const std::function<const StateManifold&(StateKey)>& manifold = {});

}  // namespace canyon
