#include "solver/estimation/clock_jump.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace canyon {

double receiverClockJump(const EpochResiduals& predicted) {
  std::vector<double> r;
  for (const SatelliteResidual& s : predicted.satellites) r.push_back(s.residual);
  if (r.empty()) return 0;
  std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
  const double steps = std::round(r[r.size() / 2] / kClockJumpStepM);
  return std::isfinite(steps) ? steps * kClockJumpStepM : 0;
}

}  // namespace canyon
