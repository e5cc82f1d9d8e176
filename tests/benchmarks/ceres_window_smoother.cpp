#include "ceres_window_smoother.h"

#include <ceres/ceres.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include "solver/incremental/schur_marginal.h"

namespace canyon::bench {
namespace {

constexpr double kWindowToleranceS = 1e-3;  // the reference smoother's rule

// A canyon factor as a Ceres cost function: residual r = W e (whitened), Jacobians W de/dx,
// exactly what the canyon smoothers see (Factor::linearize), copied into Ceres' row-major blocks.
class FactorCost final : public ceres::CostFunction {
 public:
  FactorCost(FactorPtr factor, const std::vector<int>& dims) : factor_(std::move(factor)), states_(dims.size()) {
    set_num_residuals(factor_->residualDimension());
    for (size_t k = 0; k < dims.size(); ++k) {
      mutable_parameter_block_sizes()->push_back(dims[k]);
      states_[k].resize(dims[k]);
      pointers_.push_back(&states_[k]);
    }
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    for (size_t k = 0; k < states_.size(); ++k)
      states_[k] = Eigen::Map<const VecX>(parameters[k], states_[k].size());
    const Linearization lin = factor_->linearize(pointers_);
    Eigen::Map<VecX>(residuals, lin.residual.size()) = lin.residual;
    if (jacobians)
      for (size_t k = 0; k < states_.size(); ++k)
        if (jacobians[k])
          Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
              jacobians[k], lin.jacobians[k].rows(), lin.jacobians[k].cols()) = lin.jacobians[k];
    return lin.residual.allFinite();
  }

 private:
  FactorPtr factor_;
  mutable std::vector<VecX> states_;
  std::vector<const VecX*> pointers_;
};

}  // namespace

struct CeresWindowSmoother::Entry {
  FactorPtr factor;
  std::unique_ptr<FactorCost> cost;
};

CeresWindowSmoother::CeresWindowSmoother(CeresPeerOptions options) : Smoother(options.window), options_(options) {}
CeresWindowSmoother::~CeresWindowSmoother() = default;

void CeresWindowSmoother::addState(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold) {
  if (!states_.empty() && key <= states_.rbegin()->first) throw std::invalid_argument("states must come in key order");
  if (!manifold.euclidean()) throw std::invalid_argument("the Ceres peer smoother takes Euclidean states only");
  states_[key] = Slot{time, initial};
}

void CeresWindowSmoother::addFactor(FactorPtr factor) {
  std::vector<int> dims;
  for (StateKey k : factor->keys()) {
    if (!states_.count(k)) throw std::invalid_argument("factor refers to a state outside the window");
    dims.push_back(static_cast<int>(states_.at(k).value.size()));
  }
  auto entry = std::make_unique<Entry>();
  entry->cost = std::make_unique<FactorCost>(factor, dims);
  entry->factor = std::move(factor);
  factors_.push_back(std::move(entry));
}

std::vector<StateKey> CeresWindowSmoother::activeKeys() const {
  std::vector<StateKey> keys;
  for (const auto& [k, s] : states_) keys.push_back(k);
  return keys;
}

void CeresWindowSmoother::marginalizeOldest() {
  const StateKey oldest = states_.begin()->first;
  std::vector<std::unique_ptr<Entry>> kept, consumed;
  for (auto& e : factors_) {
    const auto& keys = e->factor->keys();
    (std::find(keys.begin(), keys.end(), oldest) != keys.end() ? consumed : kept).push_back(std::move(e));
  }
  // Linearised at the current estimate, as the reference smoother marginalises.
  std::vector<Linearization> lins;
  lins.reserve(consumed.size());
  for (const auto& e : consumed) {
    std::vector<const VecX*> at;
    for (StateKey k : e->factor->keys()) at.push_back(&states_.at(k).value);
    lins.push_back(e->factor->linearize(at));
  }
  std::vector<ConsumedRows> rows;
  for (size_t i = 0; i < consumed.size(); ++i) rows.push_back({&consumed[i]->factor->keys(), &lins[i]});
  FactorPtr prior = schurMarginal(oldest, rows, [&](StateKey k) -> const VecX& { return states_.at(k).value; });
  factors_ = std::move(kept);
  departed_.push_back({oldest, states_.begin()->second.time, states_.begin()->second.value});
  states_.erase(states_.begin());
  if (prior) addFactor(prior);
}

SmootherSummary CeresWindowSmoother::update() {
  SmootherSummary summary;
  if (states_.empty()) return summary;
  const GpsNanos newest = states_.rbegin()->second.time;
  while (states_.size() > 1 && !window().isBatch() &&
         secondsBetween(states_.begin()->second.time, newest) > window().seconds() + kWindowToleranceS)
    marginalizeOldest(), ++summary.marginalized;

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (const auto& e : factors_) {
    std::vector<double*> blocks;
    for (StateKey k : e->factor->keys()) blocks.push_back(states_.at(k).value.data());
    problem.AddResidualBlock(e->cost.get(), nullptr, blocks);
  }
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  o.max_num_iterations = options_.max_iterations;
  o.parameter_tolerance = options_.parameter_tolerance;
  o.function_tolerance = options_.function_tolerance;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(o, &problem, &s);
  summary.iterations = static_cast<int>(s.iterations.size());
  summary.initial_cost = s.initial_cost;
  summary.final_cost = s.final_cost;
  summary.termination = s.termination_type == ceres::CONVERGENCE  ? SmootherTermination::Converged
                        : s.termination_type == ceres::FAILURE    ? SmootherTermination::SolveFailed
                                                                  : SmootherTermination::IterationLimit;
  if (s.termination_type == ceres::FAILURE) summary.error = s.message;
  return summary;
}

MatX CeresWindowSmoother::marginalCovariance(StateKey) const {
  throw std::logic_error("the Ceres benchmark peer computes no covariances");
}

std::vector<DepartedState> CeresWindowSmoother::takeDeparted() {
  std::vector<DepartedState> out;
  out.swap(departed_);
  return out;
}

}  // namespace canyon::bench
