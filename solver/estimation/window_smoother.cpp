#include "solver/estimation/window_smoother.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string>

#include "solver/core/loss_cost.h"
#include "solver/factors/marginal_prior_factor.h"
#include "solver/sparse/sparse_least_squares.h"

namespace canyon {
namespace {
// A state whose age equals the window stays in it: 1 s at 1 Hz keeps the current and previous state.
constexpr double kWindowToleranceS = 1e-3;
}

WindowSmoother::WindowSmoother(SmootherOptions options, double retention_s)
    : Smoother(options.window), options_(options), retention_s_(retention_s) {}

WindowSmoother::Slot WindowSmoother::makeSlot(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold) {
  if (!initial.allFinite()) throw std::invalid_argument("initial state is not finite");
  manifold.checkFits(initial.size(), key);
  return Slot{time, initial, std::move(manifold)};
}

void WindowSmoother::addState(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold) {
  if (!states_.empty() && (key <= states_.rbegin()->first || time < states_.rbegin()->second.time))
    throw std::invalid_argument("states must be added with increasing keys and times");
  states_[key] = makeSlot(key, time, initial, std::move(manifold));
}

void WindowSmoother::addFactor(FactorPtr factor) {
  for (StateKey k : factor->keys())
    if (!states_.count(k)) throw std::invalid_argument("factor refers to a state outside the window");
  if (options_.graduated_non_convexity && factor->loss().kind != LossKind::None && options_.gnc_initial_widening > 1)
    widening_[factor.get()] = options_.gnc_initial_widening;
  factors_.push_back(std::move(factor));
}

void WindowSmoother::insertState(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold) {
  if (states_.size() < 2 || key <= states_.begin()->first || key >= states_.rbegin()->first)
    throw std::invalid_argument("an inserted state must lie strictly between the oldest and newest active states");
  if (states_.count(key)) throw std::invalid_argument("a state with this key is already active");
  const auto after = states_.upper_bound(key);
  const auto before = std::prev(after);
  if (time <= before->second.time || time >= after->second.time)
    throw std::invalid_argument("an inserted state's time must lie between its neighbours' times");
  states_[key] = makeSlot(key, time, initial, std::move(manifold));
}

void WindowSmoother::removeFactor(const FactorPtr& factor) {
  const auto it = std::find(factors_.begin(), factors_.end(), factor);
  if (it == factors_.end()) throw std::invalid_argument("the factor to remove is not active");
  widening_.erase(it->get());
  factors_.erase(it);
}

std::vector<StateKey> WindowSmoother::activeKeys() const {
  std::vector<StateKey> keys;
  for (const auto& [k, s] : states_) keys.push_back(k);
  return keys;
}

std::vector<const VecX*> WindowSmoother::statesOf(const Factor& f, const std::map<StateKey, Slot>& states) const {
  std::vector<const VecX*> out;
  for (StateKey k : f.keys()) out.push_back(&states.at(k).value);
  return out;
}

double WindowSmoother::costAt(const std::map<StateKey, Slot>& states) const {
  double c = 0;
  for (const FactorPtr& f : factors_) {
    // A loss still widened (graduated non-convexity) is the one the step was solved with.
    const auto w = widening_.find(f.get());
    c += w == widening_.end() ? f->cost(statesOf(*f, states)) : costUnder(*f, statesOf(*f, states), f->loss().widened(w->second));
  }
  return c;
}

double WindowSmoother::cost() const { return costAt(states_); }

void WindowSmoother::narrowWidenedLosses() {
  for (auto it = widening_.begin(); it != widening_.end();) {
    it->second = std::max(1.0, it->second / options_.gnc_step);
    it = it->second > 1 ? std::next(it) : widening_.erase(it);
  }
}

Linearization WindowSmoother::linearizeFactor(const FactorPtr& f) {
  const std::vector<const VecX*> x = statesOf(*f, states_);
  if (const auto w = widening_.find(f.get()); w != widening_.end()) {
    const RobustLoss wide = f->loss().widened(w->second);
    return f->linearizeWith(x, f->robustWeighting(x, &wide));
  }
  if (options_.relinearize_every_iteration) return f->linearize(x);
  auto it = linearizations_.find(f.get());
  bool fresh = it == linearizations_.end();
  const std::vector<StateKey>& keys = f->keys();
  for (size_t i = 0; !fresh && i < x.size(); ++i)
    fresh = states_.at(keys[i]).manifold.tangentDistance(it->second.point[i], *x[i]) > options_.relinearize_threshold;
  if (fresh) {
    CachedLinearization c{f->linearize(x), {}};
    for (const VecX* v : x) c.point.push_back(*v);
    it = linearizations_.insert_or_assign(f.get(), std::move(c)).first;
    return it->second.lin;
  }
  Linearization moved = it->second.lin;
  for (size_t i = 0; i < x.size(); ++i) {
    moved.residual += moved.jacobians[i] * states_.at(keys[i]).manifold.localCoordinates(it->second.point[i], *x[i]);
  }
  return moved;
}

void WindowSmoother::marginalizeOldest() {
  const StateKey oldest = states_.begin()->first;
  Marginalization m{oldest, states_.begin()->second, {}, nullptr};

  // The factors touching the oldest state, and the other states they reach.
  std::vector<FactorPtr> kept;
  std::set<StateKey> neighbor_set;
  for (FactorPtr& f : factors_) {
    const auto& keys = f->keys();
    if (std::find(keys.begin(), keys.end(), oldest) != keys.end()) {
      for (StateKey k : keys) if (k != oldest) neighbor_set.insert(k);
      m.consumed.push_back(std::move(f));
    } else {
      kept.push_back(std::move(f));
    }
  }
  factors_ = std::move(kept);

  if (!neighbor_set.empty()) {
    // Dense system over [oldest, neighbours]: H = J^T J, b = J^T r at the current estimate.
    std::vector<StateKey> order{oldest};
    order.insert(order.end(), neighbor_set.begin(), neighbor_set.end());
    std::map<StateKey, int> offset;
    int n = 0;
    for (StateKey k : order) { offset[k] = n; n += static_cast<int>(states_.at(k).value.size()); }
    MatX h = MatX::Zero(n, n);
    VecX b = VecX::Zero(n);
    for (const FactorPtr& f : m.consumed) {
      const Linearization lin = linearizeFactor(f);
      const auto& keys = f->keys();
      for (size_t i = 0; i < keys.size(); ++i) {
        const MatX& ji = lin.jacobians[i];
        b.segment(offset[keys[i]], ji.cols()) += ji.transpose() * lin.residual;
        for (size_t j = 0; j < keys.size(); ++j)
          h.block(offset[keys[i]], offset[keys[j]], ji.cols(), lin.jacobians[j].cols()) += ji.transpose() * lin.jacobians[j];
      }
    }
    const int d = static_cast<int>(m.slot.value.size());
    const MatX h_oo = h.topLeftCorner(d, d);
    const MatX h_no = h.bottomLeftCorner(n - d, d);
    const MatX h_nn = h.bottomRightCorner(n - d, n - d);
    const Eigen::LDLT<MatX> ldlt(h_oo);
    const MatX schur = h_nn - h_no * ldlt.solve(h_no.transpose());
    const VecX grad = b.tail(n - d) - h_no * ldlt.solve(b.head(d));
    std::vector<StateKey> keys(neighbor_set.begin(), neighbor_set.end());
    std::vector<VecX> x0;
    std::vector<StateManifold> manifolds;
    for (StateKey k : keys) {
      x0.push_back(states_.at(k).value);
      manifolds.push_back(states_.at(k).manifold);
    }
    m.prior = std::make_shared<MarginalPriorFactor>(keys, x0, schur, grad, std::move(manifolds));
    factors_.push_back(m.prior);
  }
  for (const FactorPtr& f : m.consumed) {
    linearizations_.erase(f.get());
    widening_.erase(f.get());
  }
  departed_.push_back({oldest, m.slot.time, m.slot.value});
  states_.erase(states_.begin());
  history_.push_back(std::move(m));
}

void WindowSmoother::restoreNewestMarginalization() {
  Marginalization m = std::move(history_.back());
  history_.pop_back();
  if (m.prior) {
    linearizations_.erase(m.prior.get());
    auto it = std::find(factors_.begin(), factors_.end(), m.prior);
    if (it != factors_.end()) factors_.erase(it);
  }
  states_[m.key] = m.slot;
  for (FactorPtr& f : m.consumed) factors_.push_back(std::move(f));
}

void WindowSmoother::dropExpiredHistory() {
  if (states_.empty()) return;
  const GpsNanos newest = states_.rbegin()->second.time;
  while (!history_.empty() && secondsBetween(history_.front().slot.time, newest) > retention_s_ + kWindowToleranceS)
    history_.pop_front();
}

void WindowSmoother::applyWindow(SmootherSummary& summary) {
  if (states_.empty()) return;
  const GpsNanos newest = states_.rbegin()->second.time;
  auto outside = [&](GpsNanos t) {
    return !window().isBatch() && secondsBetween(t, newest) > window().seconds() + kWindowToleranceS;
  };
  // Grow: bring back the most recent marginalisations whose state fits the window again. A
  // prior in history is only restorable while the prior it produced is still in the graph.
  while (!history_.empty() && !outside(history_.back().slot.time)) {
    restoreNewestMarginalization();
    ++summary.restored;
  }
  while (states_.size() > 1 && outside(states_.begin()->second.time)) {
    marginalizeOldest();
    ++summary.marginalized;
  }
  dropExpiredHistory();
}

SmootherSummary WindowSmoother::update() {
  SmootherSummary summary;
  applyWindow(summary);
  if (states_.empty()) return summary;

  std::map<StateKey, int> offset;
  int n = 0;
  for (const auto& [k, s] : states_) { offset[k] = n; n += static_cast<int>(s.value.size()); }

  double lambda = options_.levenberg_marquardt ? options_.initial_lambda : 0.0;
  double current = costAt(states_);
  summary.initial_cost = current;
  summary.termination = SmootherTermination::IterationLimit;  // unless the loop ends sooner
  for (int it = 0; it < options_.max_iterations; ++it) {
    SparseLeastSquares system(n);
    for (const FactorPtr& f : factors_) {
      const Linearization lin = linearizeFactor(f);
      std::vector<int> cols;
      for (StateKey k : f->keys()) cols.push_back(offset[k]);
      system.addRows(lin.residual, cols, lin.jacobians);
    }
    LinearSolveStatus info;
    const VecX dx = system.solve(options_.linear_solver, lambda, &info);
    summary.iterations = it + 1;
    summary.rank_deficiency = std::max(summary.rank_deficiency, info.rank_deficiency);
    if (!info.ok) {
      if (options_.levenberg_marquardt && lambda < 1e8) { lambda = std::max(lambda * 10, 1e-6); continue; }
      summary.error = info.error;
      summary.termination = SmootherTermination::SolveFailed;
      break;
    }
    std::map<StateKey, Slot> candidate = states_;
    bool diverged = false;
    for (auto& [k, s] : candidate) {
      // (Euclidean: in place, without the copy of the step retract() takes.)
      if (s.manifold.euclidean()) s.value += dx.segment(offset[k], s.value.size());
      else s.manifold.retract(s.value, dx.segment(offset[k], s.value.size()));
      diverged |= isDivergedState(s.value);
    }
    if (diverged) {
      summary.error = "the linear solve gave a non-finite or diverging step (a state beyond 1e12); the estimate was kept";
      summary.termination = SmootherTermination::SolveFailed;
      break;
    }
    const double next = costAt(candidate);
    if (!options_.levenberg_marquardt || (std::isfinite(next) && next <= current)) {
      states_ = std::move(candidate);
      current = next;
      lambda /= 10;
      // Not converged while a loss is still widened: the narrower problem has its own optimum.
      const bool narrowing = !widening_.empty();
      if (narrowing) {
        narrowWidenedLosses();
        current = costAt(states_);  // the narrower problem's cost
      }
      if (!narrowing && dx.lpNorm<Eigen::Infinity>() < options_.step_tolerance) {
        summary.termination = SmootherTermination::Converged;
        break;
      }
    } else {
      lambda = std::max(lambda * 10, 1e-6);  // reject the step and damp more
      if (lambda > 1e8) { summary.termination = SmootherTermination::NoProgress; break; }
    }
  }
  summary.final_cost = current;
  return summary;
}

MatX WindowSmoother::marginalCovariance(StateKey key) const {
  std::map<StateKey, int> offset;
  int n = 0;
  for (const auto& [k, s] : states_) { offset[k] = n; n += static_cast<int>(s.value.size()); }
  SparseLeastSquares system(n);
  for (const FactorPtr& f : factors_) {
    const Linearization lin = f->linearize(statesOf(*f, states_));
    std::vector<int> cols;
    for (StateKey k : f->keys()) cols.push_back(offset.at(k));
    system.addRows(lin.residual, cols, lin.jacobians);
  }
  return system.covarianceBlock(offset.at(key), static_cast<int>(states_.at(key).value.size()), nullptr);
}

std::vector<DepartedState> WindowSmoother::takeDeparted() {
  std::vector<DepartedState> out;
  out.swap(departed_);
  return out;
}

}  // namespace canyon
