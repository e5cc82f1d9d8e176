// A late state inserted between two window states (the transition between them removed and
// replaced by two, as FgoEstimator does for a late epoch) gives the incremental smoother the same
// estimate as the reference smoother; removing or inserting what is not there is refused.
#include <gtest/gtest.h>

#include "solver/window.h"

#include "incremental_test_graphs.h"
#include "solver/estimation/window_smoother.h"
#include "solver/factors/pseudorange_factor.h"
#include "solver/factors/transition_factor.h"
#include "solver/incremental/incremental_smoother.h"

namespace canyon {
namespace {

using testing::GraphOptions;
using testing::makeTcGraph;

// Half of an interval of the process model: position moves by velocity * dt/2, clocks by drift * dt/2.
ProcessModel halfStep(const ProcessModel& full) {
  ProcessModel m = full;
  m.F = MatX::Identity(full.F.rows(), full.F.cols());
  m.F.block<3, 3>(StateLayout::kPosition, StateLayout::kVelocity) = 0.5 * Mat3::Identity();
  for (int s = 0; s < kNumSystems; ++s) m.F(StateLayout::kClock + s, StateLayout::kClockDrift) = 0.5;
  m.u = VecX::Zero(full.u.size());
  m.sigmas = full.sigmas * std::sqrt(0.5);
  return m;
}

TEST(IncrementalLateState, InsertedBetweenTwoStatesMatchesTheReference) {
  GraphOptions g;
  g.epochs = 20;
  g.key_stride = 10;  // epoch k has key 10 k: room for a state between two
  const auto graph = makeTcGraph(g);
  SmootherOptions o;
  o.window = Window::ofSeconds(10.0);
  WindowSmoother reference(o);
  IncrementalSmoother incremental(o);
  const std::vector<Smoother*> both{&reference, &incremental};
  std::vector<FactorPtr> transitions(graph.size());
  for (size_t k = 0; k < graph.size(); ++k) {
    const auto& e = graph[k];
    if (e.transition) transitions[k] = std::make_shared<TransitionFactor>(e.key - 10, e.key, *e.transition);
    for (Smoother* s : both) {
      if (!e.transition) {
        s->addState(e.key, e.time, e.prior_mean);
        s->addFactor(std::make_shared<PriorFactor>(e.key, e.prior_mean, sqrtInformationFromSigmas(e.prior_sigmas)));
      } else {
        s->addState(e.key, e.time, e.transition->F * s->value(e.key - 10) + e.transition->u);
        s->addFactor(transitions[k]);
      }
      for (const FactorPtr& f : e.factors) s->addFactor(f);
      s->update();
    }
  }
  // A late epoch halfway between keys 150 and 160, with two pseudoranges of its own.
  const StateKey late = 155;
  const GpsNanos time = (graph[15].time + graph[16].time) / 2;
  const ProcessModel half = halfStep(*graph[16].transition);
  std::vector<FactorPtr> measured;
  for (int i = 0; i < 2; ++i) {
    const auto* pr = dynamic_cast<const PseudorangeFactor*>(graph[16].factors[i].get());
    ASSERT_NE(pr, nullptr);
    measured.push_back(std::make_shared<PseudorangeFactor>(late, pr->observation(), pr->sigma() * pr->sigma()));
  }
  for (Smoother* s : both) {
    s->removeFactor(transitions[16]);
    s->insertState(late, time, half.F * s->value(150) + half.u);
    s->addFactor(std::make_shared<TransitionFactor>(150, late, half));
    s->addFactor(std::make_shared<TransitionFactor>(late, 160, half));
    for (const FactorPtr& f : measured) s->addFactor(f);
    s->update();
  }
  ASSERT_EQ(reference.activeKeys(), incremental.activeKeys());
  for (StateKey k : reference.activeKeys())
    EXPECT_LT((reference.value(k).head<6>() - incremental.value(k).head<6>()).cwiseAbs().maxCoeff(), 1e-3) << "state " << k;
  EXPECT_THROW(incremental.removeFactor(transitions[16]), std::invalid_argument);
  EXPECT_THROW(incremental.insertState(late, time, incremental.value(late)), std::invalid_argument);
  EXPECT_THROW(incremental.insertState(1000, time, incremental.value(late)), std::invalid_argument);
}

}  // namespace
}  // namespace canyon
