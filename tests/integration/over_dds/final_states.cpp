#include "final_states.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "attitude_checks.h"
#include "dds_support.h"
#include "server/estimator_codes.h"
#include "support/smoothed_states.h"

namespace canyon::test {

std::size_t expectFinalStatesMatchSmoothed(const std::vector<canyon_v1_FinalState>& all, const EstimatorRun& run) {
  SCOPED_TRACE(std::string(estimatorName(run.kind)) + " final states");
  std::vector<canyon_v1_FinalState> mine;
  for (const auto& f : all)
    if (f.estimator == wireEstimatorCode(run.kind)) mine.push_back(f);
  std::sort(mine.begin(), mine.end(), [](const auto& a, const auto& b) { return a.seq < b.seq; });
  EXPECT_LE(mine.size(), run.smoothed.size());
  for (std::size_t i = 0; i < std::min(mine.size(), run.smoothed.size()); ++i) {
    EXPECT_EQ(mine[i].time_ns, run.smoothed[i].time) << "state " << i;
    if (!sameBits(stateOf(mine[i].state, couplingOf(run.kind)), run.smoothed[i].state)) {
      ADD_FAILURE() << "state " << i << " differs from the offline smoothed state";
      break;
    }
    expectAttitudeOf(mine[i].state, run.smoothed[i], couplingOf(run.kind));
  }
  return mine.size();
}

}  // namespace canyon::test
