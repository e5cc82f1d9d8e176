#pragma once
// Comparing the final (smoothed) states of two runs: a window change moves them by metres where
// the real-time estimates barely react, so window-change tests check these.
#include <vector>

#include "solver/estimation/estimator.h"

namespace canyon::test {

bool sameBits(const VecX& a, const VecX& b);

// The largest distance (m) between the positions of the states the two runs share by time.
double largestPositionShift(const std::vector<StateEstimate>& a, const std::vector<StateEstimate>& b);

}  // namespace canyon::test
