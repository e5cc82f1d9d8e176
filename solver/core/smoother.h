#pragma once
// What the factor-graph estimators need from a smoother: states and factors in, a window that can
// change between updates, estimates and covariances out. The reference WindowSmoother (re-solve
// per epoch) and the incremental smoother both provide it, so they can be held against each other.
//
// Each state brings its manifold when it is added (core/state_manifold.h; Euclidean unless
// given): a smoother solves for the tangent at each state's linearisation point and moves the
// state by retraction, measures distances (relinearisation, convergence) in the tangent, and makes
// its marginal priors on the tangent at their linearisation point. A Euclidean state is updated
// by x += dx exactly as before manifolds existed.
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "solver/core/factor.h"
#include "solver/core/state_manifold.h"
#include "solver/time.h"
#include "solver/window.h"

namespace canyon {

// How an update's iterations ended.
enum class SmootherTermination {
  NoStates,        // nothing to optimise (no active state)
  Converged,       // the step fell below the tolerance / nothing left to relinearise
  IterationLimit,  // max_iterations done without converging (the estimate is the last step's)
  NoProgress,      // Levenberg-Marquardt damped to its limit without lowering the cost
  SolveFailed,     // the linear solve failed; the estimate before it was kept (see error)
};
std::string_view terminationName(SmootherTermination t);  // "no states", "converged", ...

struct SmootherSummary {
  SmootherTermination termination = SmootherTermination::NoStates;
  int iterations = 0;
  double initial_cost = 0;
  double final_cost = 0;
  int rank_deficiency = 0;      // > 0: the window was not fully determined (priors kept it finite)
  int marginalized = 0;         // states that left the window in this update
  int restored = 0;             // states brought back by a larger window
  int relinearized = 0;         // factors relinearised (incremental smoother)
  std::string error;            // non-empty when a linear solve failed (the estimate was kept)

  bool converged() const { return termination == SmootherTermination::Converged; }
  // One line for logs: how it ended, iterations, cost before and after, what the window did,
  // and the error if any.
  std::string briefReport() const;
};

// No quantity in a canyon state comes near this (ECEF m, m/s, receiver clocks in m): a step that
// takes a state past it, or to a non-finite value, diverged and is not taken.
inline constexpr double kDivergedMagnitude = 1e12;
inline bool isDivergedState(const VecX& x) { return !x.allFinite() || x.cwiseAbs().maxCoeff() > kDivergedMagnitude; }

struct DepartedState {
  StateKey key;
  GpsNanos time;
  VecX value;  // the estimate when it left the window
};

class Smoother {
 public:
  explicit Smoother(Window window) : window_(window) {}
  virtual ~Smoother() = default;
  // States must be added with increasing keys and non-decreasing times. manifold: how an update
  // moves the state (Euclidean by default); throws std::invalid_argument when it does not fit.
  virtual void addState(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold = {}) = 0;
  // Every key of the factor must be an active state; throws std::invalid_argument otherwise.
  virtual void addFactor(FactorPtr factor) = 0;
  // For a measurement that arrived late: a state between two active ones (oldest < key < newest,
  // its time between theirs). The caller then replaces the factors that joined its neighbours.
  // Throws std::invalid_argument when the key or time is not strictly inside the window, and
  // std::logic_error when the smoother cannot insert (the default).
  virtual void insertState(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold = {}) {
    throw std::logic_error("not supported by this smoother");
  }
  // Removes an active factor (the pointer that was added). Throws std::invalid_argument when it is
  // not active, std::logic_error when the smoother cannot remove factors (the default).
  virtual void removeFactor(const FactorPtr& factor) {
    throw std::logic_error("not supported by this smoother");
  }
  // Applies the window (marginalising or restoring states), then optimises the active states.
  virtual SmootherSummary update() = 0;

  // The window in force; a new one takes effect at the next update(). Every smoother has one,
  // kept here (the one copy: SmootherOptions::window is only where it starts).
  void setWindow(Window window) { window_ = window; }
  Window window() const { return window_; }

  virtual bool isActive(StateKey key) const = 0;
  virtual const VecX& value(StateKey key) const = 0;
  virtual const StateManifold& manifold(StateKey key) const = 0;
  virtual GpsNanos time(StateKey key) const = 0;
  virtual std::vector<StateKey> activeKeys() const = 0;
  virtual StateKey newestKey() const = 0;
  virtual bool empty() const = 0;
  virtual size_t activeFactorCount() const = 0;
  // Marginal covariance of one active state at the current estimate.
  virtual MatX marginalCovariance(StateKey key) const = 0;
  // States that left the window since the last call, oldest first.
  virtual std::vector<DepartedState> takeDeparted() = 0;

 private:
  Window window_;
};

}  // namespace canyon
