#pragma once
// canyon's incremental smoother (docs/performance.md, "How the incremental smoother works"). The
// window's factorisation is kept across epochs and modified, not rebuilt: CHOLMOD LDL'
// (SmootherOptions::linear_solver = Cholesky) or the R of a QR factorisation (QR), behind
// LinearFactorization. It holds the same window, history and marginalisation semantics as the
// reference WindowSmoother, and converges to the same optimum.
//
// One update():
//  1. grow: the most recent marginalisations whose state fits the window again are restored (their
//     prior is removed, the state and its raw factors come back), which asks for a refactorisation;
//  2. refactorise from the stored linearisations when asked, when the reserved positions run out,
//     and every refactor_every updates while states leave the window: CAMD order of the state graph
//     with the states due to leave before the next refactorisation first (oldest first), the newest
//     state last, then room for max(refactor_every, window) more states;
//  3. new states take the reserved positions at the end; new factors are linearised and enter as
//     row updates. A new state the factors leave undetermined gets a weak RegularizationFactor on
//     the missing directions, reported as rank deficiency;
//  4. shrink: states older than the window leave oldest first. The oldest state is eliminated
//     first, so marginalising it is dropping its part of the factor (the remaining factor is that
//     of the Schur complement); the MarginalPriorFactor it leaves is kept explicitly for later
//     refactorisations, and the marginalisation is kept for retention_s so the window can grow;
//  5. solve by partial back-substitution (each state's solution is a step on its tangent at its
//     linearisation point, applied by retraction: core/smoother.h), then relinearise every state whose estimate moved more
//     than relinearize_threshold from its linearisation point (fluid, as iSAM2) and reweight every
//     robust factor whose IRLS weight changed by more than reweight_tolerance (or whose mixture
//     component changed), each by replacing the factor's rows; repeat until nothing is left to
//     relinearise or reweight or the step falls below step_tolerance (converged: IRLS to its
//     tolerance inside the update, not one step per update as iSAM2) or max_iterations. With graduated_non_convexity a new robust factor's
//     loss starts widened and narrows by gnc_step per iteration. A step that raises the cost of
//     the factors on the relinearised states is damped (Levenberg-Marquardt) until it lowers it.
//
// Factors are checked on entry (checkFactor) and refused with std::invalid_argument. Memory is
// bounded by window + retention: nothing is kept per epoch beyond them.
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <unordered_map>
#include <vector>

#include "solver/core/estimator_options.h"
#include "solver/core/smoother.h"
#include "solver/incremental/linear_factorization.h"

namespace canyon {

class IncrementalSmoother final : public Smoother {
 public:
  explicit IncrementalSmoother(SmootherOptions options, double retention_s = std::numeric_limits<double>::infinity());
  ~IncrementalSmoother() override;

  void addState(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold = {}) override;
  void addFactor(FactorPtr factor) override;
  // A late state strictly between the oldest and newest active ones, and the removal of a factor
  // (the transition it splits): both are taken at the next update() by a full refactorisation.
  void insertState(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold = {}) override;
  void removeFactor(const FactorPtr& factor) override;
  SmootherSummary update() override;

  void setMaxIterations(int n) { options_.max_iterations = n; }

  bool isActive(StateKey key) const override { return states_.count(key) > 0; }
  const VecX& value(StateKey key) const override { return states_.at(key).value; }
  const StateManifold& manifold(StateKey key) const override { return states_.at(key).manifold; }
  GpsNanos time(StateKey key) const override { return states_.at(key).time; }
  std::vector<StateKey> activeKeys() const override;
  StateKey newestKey() const override;
  bool empty() const override { return states_.empty(); }
  size_t activeFactorCount() const override { return factors_.size(); }
  // Newest state: read off the end of the factor; any other active state: one solve per column.
  MatX marginalCovariance(StateKey key) const override;
  std::vector<DepartedState> takeDeparted() override;

  size_t retainedMarginalizations() const { return history_.size(); }
  // Total cost of the active factors at the current estimate.
  double cost() const;

  // What the smoother holds, for checks that memory stays bounded.
  struct Footprint {
    size_t states = 0;            // active
    size_t factors = 0;           // active (raw factors, marginal and regularisation priors)
    size_t retained_states = 0;   // marginalisations in the history
    size_t retained_factors = 0;  // raw factors and priors those keep
    long positions = 0;           // of the factorisation: window, reserve, and states dropped since the last refactorisation
    size_t stored_entries = 0;    // numbers held by the factorisation
  };
  Footprint footprint() const;
  int refactorizations() const { return refactorizations_; }

  // What the last update() did, for benchmarks and diagnostics.
  struct UpdateWork {
    long swept_positions = 0;    // recomputed by back-substitution, over all iterations
    int moved_states = 0;        // states whose estimate the solves changed (first iteration)
    int relinearized_states = 0;
    bool refactorized = false;
  };
  const UpdateWork& lastUpdateWork() const { return work_; }

 private:
  using FactorId = std::uint64_t;
  struct StateRecord {
    GpsNanos time = 0;
    VecX lin;            // linearisation point of its factors
    VecX value;          // the estimate: lin (+) the solution at its positions (the tangent at lin)
    StateManifold manifold;
    long position = -1;  // first position in the factorisation, -1 while not laid out
    bool fresh = true;   // added since the last update, not placed yet
    std::vector<FactorId> factors;       // active factors on it
    std::map<StateKey, int> neighbors;   // states sharing a factor with it, and how many factors
    long moved_index = -1;               // scratch: its place in the last solve's moved states
    int dim() const { return static_cast<int>(value.size()); }
  };
  struct FactorRecord {
    FactorPtr factor;
    LinearizedRows rows;     // as added to the factorisation
    bool in_system = false;  // the rows are in the factorisation
    double widening = 1.0;   // graduated non-convexity: the loss is weighed widened by this
  };
  struct Marginalization {
    StateKey key;
    GpsNanos time;
    VecX value;
    StateManifold manifold;
    std::vector<FactorPtr> consumed;  // the factors that touched the state
    FactorPtr prior;                  // the marginal prior they became (may be null)
  };

  bool outside(GpsNanos t, GpsNanos newest) const;
  FactorId registerFactor(FactorPtr factor);
  void unregisterFactor(FactorId id);
  LinearizedRows linearize(const FactorRecord& record) const;
  RobustWeighting weightingAtEstimate(const FactorRecord& record) const;
  // The robust weight changed by more than reweight_tolerance, or a mixture changed component.
  bool weightMoved(const FactorRecord& record, const RobustWeighting& now) const;
  std::vector<const VecX*> valuesOf(const Factor& f) const;
  void refreshReach(const StateRecord& s);
  // A state record at its initial value; throws std::invalid_argument for a bad value or manifold.
  static StateRecord makeRecord(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold, bool fresh);
  int expectedDepartures(const std::vector<StateKey>& layout) const;

  void restoreFitting(SmootherSummary& summary);
  void rebuild(SmootherSummary& summary);
  void placeFreshStates(SmootherSummary& summary);
  void regularizeFresh(const std::vector<StateKey>& fresh, long begin, SmootherSummary& summary);
  void marginalizeOutside(SmootherSummary& summary);
  void marginalizeOldest(SmootherSummary& summary);
  void dropExpiredHistory();

  void optimize(SmootherSummary& summary);
  // One step of graduated non-convexity: narrows every widened loss and adds its factor to ids.
  void narrowWidenedLosses(std::set<FactorId>& ids);
  long refreshValues(long low, std::vector<StateRecord*>& changed, std::vector<VecX>& before);
  // Records s as moved by the last solve (its value before it in `before`).
  static void noteChanged(StateRecord& s, std::vector<StateRecord*>& changed, std::vector<VecX>& before);
  // s = lin (+) step for a state with rotation blocks.
  static void refreshOnManifold(StateRecord& s, const double* step, std::vector<StateRecord*>& changed,
                                std::vector<VecX>& before);
  bool stepLowersCost(const std::vector<FactorId>& ids, const std::unordered_map<const StateRecord*, VecX>& before) const;
  bool acceptOrDamp(const std::vector<StateRecord*>& relin, const std::vector<StateRecord*>& changed,
                    const std::vector<VecX>& before, double& lambda, SmootherSummary& summary);
  void restoreUndamped(SmootherSummary& summary);  // the factorisation without the damping rows
  double costOf(const std::vector<FactorId>& ids) const;
  void replaceRows(std::vector<std::pair<FactorId, LinearizedRows>>& replacements, SmootherSummary& summary);

  SmootherTuning options_;  // the window is the Smoother base's
  double retention_s_;
  std::map<StateKey, StateRecord> states_;
  std::unordered_map<FactorId, FactorRecord> factors_;
  std::unordered_map<const Factor*, FactorId> prior_ids_;  // the marginal priors made here
  FactorId next_id_ = 0;
  int robust_factors_ = 0;
  std::vector<FactorId> added_this_update_;
  std::vector<FactorId> widened_;  // robust factors whose loss is still widened (GNC)
  std::deque<Marginalization> history_;
  std::vector<DepartedState> departed_;

  std::unique_ptr<LinearFactorization> linear_;
  long size_ = 0;        // positions in the factorisation
  long active_end_ = 0;  // one past the last position of a placed state
  std::vector<StateRecord*> owner_;  // the state at each position (null: free or dropped)
  std::vector<long> reach_;          // per position: lowest position sharing a factor with it
  std::set<long> live_positions_;    // first positions of the placed states
  std::vector<StateRecord*> changed_;  // scratch of optimize(): states the last solve moved,
  std::vector<VecX> before_;           // and where they were (kept to avoid reallocating)
  int updates_since_rebuild_ = 0;
  int marginalized_since_rebuild_ = 0;
  UpdateWork work_;
  bool rebuild_requested_ = false;
  int refactorizations_ = 0;
};

}  // namespace canyon
