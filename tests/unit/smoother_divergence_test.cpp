// A step that would take a state to a non-finite value or far beyond any quantity of a canyon
// state (1e12) is not taken by either smoother: the update says so (SolveFailed and an error)
// and keeps the estimate, instead of handing the next epoch's prediction an overflow.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "solver/core/smoother.h"
#include "solver/estimation/window_smoother.h"
#include "solver/factors/prior_factor.h"
#include "solver/incremental/incremental_smoother.h"

namespace canyon {
namespace {

std::unique_ptr<Smoother> makeBackend(bool incremental, bool levenberg_marquardt) {
  SmootherOptions o;
  o.levenberg_marquardt = levenberg_marquardt;
  if (incremental) return std::make_unique<IncrementalSmoother>(o);
  return std::make_unique<WindowSmoother>(o);
}

// One two-component state pulled towards `target` by a prior, from zero.
SmootherSummary pullTowards(Smoother& s, double target) {
  s.addState(0, 0, VecX::Zero(2));
  s.addFactor(std::make_shared<PriorFactor>(0, VecX::Constant(2, target), MatX::Identity(2, 2)));
  return s.update();
}

TEST(SmootherDivergence, AStepBeyondAnyStateMagnitudeIsReportedAndNotTaken) {
  for (bool incremental : {true, false})
    for (bool lm : {true, false}) {
      const std::string which = std::string(incremental ? "incremental" : "reference") + (lm ? " LM" : " GN");
      auto s = makeBackend(incremental, lm);
      const SmootherSummary summary = pullTowards(*s, 1e13);
      EXPECT_EQ(summary.termination, SmootherTermination::SolveFailed) << which;
      EXPECT_NE(summary.error.find("diverging"), std::string::npos) << which << ": " << summary.error;
      EXPECT_EQ(s->value(0), VecX::Zero(2)) << which;
    }
}

TEST(SmootherDivergence, ALargeButPlausibleStepIsTaken) {
  for (bool incremental : {true, false}) {
    auto s = makeBackend(incremental, true);
    const SmootherSummary summary = pullTowards(*s, 6.4e6);  // an ECEF position from the origin
    EXPECT_TRUE(summary.error.empty()) << summary.error;
    EXPECT_NEAR(s->value(0)(0), 6.4e6, 1e-3);
  }
}

}  // namespace
}  // namespace canyon
