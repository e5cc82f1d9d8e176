#pragma once
// The motion model (22)-(25), INS factor (26)-(29) and clock random walk between two consecutive
// states, as one factor built from a ProcessModel: e = x_k - (F x_{k-1} + u), noise diag(sigmas).
// Linear in both states.
#include "solver/core/factor.h"
#include "solver/core/process_model.h"

namespace canyon {

class TransitionFactor final : public Factor {
 public:
  TransitionFactor(StateKey previous, StateKey next, ProcessModel model);
  std::string_view type() const override { return "transition"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;
  const ProcessModel& model() const { return model_; }

 private:
  ProcessModel model_;
};

}  // namespace canyon
