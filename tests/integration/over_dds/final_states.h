#pragma once
// FinalState samples against the offline runner's smoothed states.
#include <vector>

#include "idl/dds.h"
#include "solver/evaluation/offline_run.h"

namespace canyon::test {

// The FinalStates of run.kind among `all`, in publication order: each is, bit for bit and in every
// component (the attitude too), the offline runner's smoothed state at the same index (so they form a prefix of it).
// Returns how many there were.
std::size_t expectFinalStatesMatchSmoothed(const std::vector<canyon_v1_FinalState>& all, const EstimatorRun& run);

}  // namespace canyon::test
