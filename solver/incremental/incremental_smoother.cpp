#include "solver/incremental/incremental_smoother.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string>

#include "solver/core/loss_cost.h"
#include "solver/incremental/cholesky_factorization.h"
#include "solver/incremental/elimination_order.h"
#include "solver/incremental/factor_check.h"
#include "solver/incremental/qr_factorization.h"
#include "solver/incremental/regularization_factor.h"
#include "solver/incremental/schur_marginal.h"

namespace canyon {
namespace {

// A state whose age equals the window stays in it (the reference's rule, to the same tolerance).
constexpr double kWindowToleranceS = 1e-3;
// A direction of a new state with less information than this (sigma above 10 km) is undetermined;
// it is held by a prior of this information instead (sigma 1 km).
constexpr double kUndeterminedInformation = 1e-8;
constexpr double kRegularizationInformation = 1e-6;

std::unique_ptr<LinearFactorization> makeFactorization(LinearSolverKind kind) {
  if (kind == LinearSolverKind::QR) return std::make_unique<QrFactorization>();
  return std::make_unique<CholeskyFactorization>();
}

// A relinearised factor keeps its previous Jacobian when no entry of a block moved by more than
// this fraction of the block's largest entry (then only its right-hand side changes, which is much
// cheaper). A pseudorange's line of sight turns by (move / range), about 5e-8 per metre: moves of
// metres keep the Jacobian, and the slope error this leaves over the relinearisation threshold is
// below 1e-6 of it, in sigma units.
constexpr double kJacobianTolerance = 1e-6;

void keepJacobiansIfClose(const LinearizedRows& old_rows, LinearizedRows& new_rows) {
  if (old_rows.positions != new_rows.positions) return;
  for (size_t k = 0; k < new_rows.lin.jacobians.size(); ++k) {
    const MatX& a = old_rows.lin.jacobians[k];
    const MatX& b = new_rows.lin.jacobians[k];
    if (a.rows() != b.rows() || a.cols() != b.cols()) return;
    const double scale = a.cwiseAbs().maxCoeff();
    if ((a - b).cwiseAbs().maxCoeff() > kJacobianTolerance * scale) return;
  }
  new_rows.lin.jacobians = old_rows.lin.jacobians;
}

}  // namespace

IncrementalSmoother::IncrementalSmoother(SmootherOptions options, double retention_s)
    : Smoother(options.window), options_(options), retention_s_(retention_s) {
  if (options_.max_iterations < 1) throw std::invalid_argument("smoother max_iterations must be at least 1");
  if (options_.refactor_every < 1) throw std::invalid_argument("smoother refactor_every must be at least 1");
  if (!(options_.relinearize_threshold > 0)) throw std::invalid_argument("smoother relinearize_threshold must be positive");
  if (!(options_.wildfire_threshold >= 0)) throw std::invalid_argument("smoother wildfire_threshold must be >= 0");
  if (!(options_.reweight_tolerance > 0)) throw std::invalid_argument("smoother reweight_tolerance must be positive");
  if (std::isnan(retention_s_) || retention_s_ < 0) throw std::invalid_argument("smoother retention must be >= 0 seconds");
}

IncrementalSmoother::~IncrementalSmoother() = default;

// ---------------------------------------------------------------------------------------------
// Input

void IncrementalSmoother::addState(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold) {
  if (!states_.empty() && (key <= states_.rbegin()->first || time < states_.rbegin()->second.time))
    throw std::invalid_argument("states must be added with increasing keys and times (state " + std::to_string(key) + ")");
  states_.emplace(key, makeRecord(key, time, initial, std::move(manifold), true));
}

IncrementalSmoother::StateRecord IncrementalSmoother::makeRecord(StateKey key, GpsNanos time, const VecX& initial,
                                                                 StateManifold manifold, bool fresh) {
  if (initial.size() == 0) throw std::invalid_argument("state " + std::to_string(key) + " has no components");
  if (!initial.allFinite()) throw std::invalid_argument("initial value of state " + std::to_string(key) + " is not finite");
  manifold.checkFits(initial.size(), key);
  StateRecord s;
  s.time = time;
  s.lin = initial;
  s.value = initial;
  s.manifold = std::move(manifold);
  s.fresh = fresh;
  return s;
}

void IncrementalSmoother::addFactor(FactorPtr factor) {
  if (!factor) throw std::invalid_argument("factor is null");
  const std::vector<StateKey>& keys = factor->keys();
  std::set<StateKey> distinct(keys.begin(), keys.end());
  if (distinct.size() != keys.size())
    throw std::invalid_argument(std::string(factor->type()) + " factor names a state twice");
  for (StateKey k : keys)
    if (!states_.count(k))
      throw std::invalid_argument(std::string(factor->type()) + " factor refers to state " + std::to_string(k) +
                                  ", which is not in the window");
  checkFactor(*factor, valuesOf(*factor));
  const bool widen = options_.graduated_non_convexity && factor->loss().kind != LossKind::None &&
                     options_.gnc_initial_widening > 1;
  const FactorId id = registerFactor(std::move(factor));
  added_this_update_.push_back(id);
  if (widen) {
    factors_.at(id).widening = options_.gnc_initial_widening;
    widened_.push_back(id);
  }
}

void IncrementalSmoother::insertState(StateKey key, GpsNanos time, const VecX& initial, StateManifold manifold) {
  if (states_.size() < 2 || key <= states_.begin()->first || key >= states_.rbegin()->first)
    throw std::invalid_argument("an inserted state must lie strictly between the oldest and newest active states");
  if (states_.count(key)) throw std::invalid_argument("a state with key " + std::to_string(key) + " is already active");
  const auto after = states_.upper_bound(key);
  const auto before = std::prev(after);
  if (time <= before->second.time || time >= after->second.time)
    throw std::invalid_argument("an inserted state's time must lie between its neighbours' times");
  // Not fresh: laid out by the refactorisation, in its place in time.
  states_.emplace(key, makeRecord(key, time, initial, std::move(manifold), false));
  rebuild_requested_ = true;
}

void IncrementalSmoother::removeFactor(const FactorPtr& factor) {
  for (const auto& [id, r] : factors_) {
    if (r.factor != factor) continue;
    // Its rows stay in the factorisation until the refactorisation at the next update(): taking
    // them out now could leave a state undetermined until the factors replacing it arrive.
    if (r.in_system) rebuild_requested_ = true;
    unregisterFactor(id);
    return;
  }
  throw std::invalid_argument("the factor to remove is not active");
}

// ---------------------------------------------------------------------------------------------
// Bookkeeping

bool IncrementalSmoother::outside(GpsNanos t, GpsNanos newest) const {
  return !window().isBatch() && secondsBetween(t, newest) > window().seconds() + kWindowToleranceS;
}

IncrementalSmoother::FactorId IncrementalSmoother::registerFactor(FactorPtr factor) {
  const FactorId id = next_id_++;
  const std::vector<StateKey>& keys = factor->keys();
  for (StateKey a : keys) {
    StateRecord& s = states_.at(a);
    s.factors.push_back(id);
    for (StateKey b : keys)
      if (b != a) ++s.neighbors[b];
  }
  if (factor->loss().kind != LossKind::None) ++robust_factors_;
  factors_.emplace(id, FactorRecord{std::move(factor), {}, false});
  return id;
}

void IncrementalSmoother::unregisterFactor(FactorId id) {
  auto it = factors_.find(id);
  if (it == factors_.end()) return;
  const std::vector<StateKey>& keys = it->second.factor->keys();
  for (StateKey a : keys) {
    auto s = states_.find(a);
    if (s == states_.end()) continue;
    auto& list = s->second.factors;
    list.erase(std::remove(list.begin(), list.end(), id), list.end());
    for (StateKey b : keys) {
      if (b == a) continue;
      auto n = s->second.neighbors.find(b);
      if (n != s->second.neighbors.end() && --n->second <= 0) s->second.neighbors.erase(n);
    }
  }
  if (it->second.factor->loss().kind != LossKind::None) --robust_factors_;
  prior_ids_.erase(it->second.factor.get());
  factors_.erase(it);
}

std::vector<const VecX*> IncrementalSmoother::valuesOf(const Factor& f) const {
  std::vector<const VecX*> out;
  for (StateKey k : f.keys()) out.push_back(&states_.at(k).value);
  return out;
}

LinearizedRows IncrementalSmoother::linearize(const FactorRecord& record) const {
  const Factor& f = *record.factor;
  std::vector<const VecX*> at;
  LinearizedRows out;
  for (StateKey k : f.keys()) {
    const StateRecord& s = states_.at(k);
    at.push_back(&s.lin);
    out.positions.push_back(s.position);
  }
  // The IRLS weight (and a mixture's component) belongs to the estimate, which differs from the
  // linearisation point of a state that has not moved enough to be relinearised.
  if (f.loss().kind == LossKind::None) out.lin = f.linearize(at);
  else out.lin = f.linearizeWith(at, weightingAtEstimate(record));
  return out;
}

RobustWeighting IncrementalSmoother::weightingAtEstimate(const FactorRecord& record) const {
  if (record.widening > 1) {
    const RobustLoss wide = record.factor->loss().widened(record.widening);
    return record.factor->robustWeighting(valuesOf(*record.factor), &wide);
  }
  return record.factor->robustWeighting(valuesOf(*record.factor));
}

void IncrementalSmoother::narrowWidenedLosses(std::set<FactorId>& ids) {
  std::vector<FactorId> still;
  for (FactorId id : widened_) {
    auto it = factors_.find(id);
    if (it == factors_.end()) continue;  // removed or marginalised meanwhile
    double& w = it->second.widening;
    w = std::max(1.0, w / options_.gnc_step);
    if (it->second.in_system) ids.insert(id);
    if (w > 1) still.push_back(id);
  }
  widened_ = std::move(still);
}

bool IncrementalSmoother::weightMoved(const FactorRecord& record, const RobustWeighting& now) const {
  const Linearization& lin = record.rows.lin;
  return std::abs(now.weight - lin.weight) > options_.reweight_tolerance * lin.weight || now.offset != lin.offset;
}

void IncrementalSmoother::refreshReach(const StateRecord& s) {
  if (s.position < 0 || s.fresh) return;
  long reach = s.position;
  for (const auto& [key, count] : s.neighbors) {
    const StateRecord& other = states_.at(key);
    if (other.position >= 0 && !other.fresh) reach = std::min(reach, other.position);
  }
  std::fill_n(reach_.begin() + s.position, s.dim(), reach);
}

int IncrementalSmoother::expectedDepartures(const std::vector<StateKey>& layout) const {
  if (window().isBatch() || layout.size() < 2) return 0;
  // Spacing of the recent states, to see which states leave before the next refactorisation.
  auto last = states_.rbegin();
  const GpsNanos newest = last->second.time;
  int count = 0;
  GpsNanos earliest = newest;
  for (auto it = last; it != states_.rend() && count < 10; ++it, ++count) earliest = it->second.time;
  const double spacing = count > 1 && newest > earliest ? secondsBetween(earliest, newest) / (count - 1) : 1.0;
  const GpsNanos horizon = newest + static_cast<GpsNanos>(spacing * (options_.refactor_every + 1) * 1e9);
  int leaving = 0;
  for (StateKey k : layout) {
    if (!outside(states_.at(k).time, horizon)) break;
    ++leaving;
  }
  return std::min<int>(leaving, static_cast<int>(layout.size()) - 1);
}

// ---------------------------------------------------------------------------------------------
// One update

SmootherSummary IncrementalSmoother::update() {
  SmootherSummary summary;
  work_ = UpdateWork{};
  if (states_.empty()) return summary;
  restoreFitting(summary);
  // Fresh states are the newest ones (addState takes increasing keys): look at the end only, so
  // that an update costs nothing per state of the window.
  long fresh_dims = 0;
  for (auto it = states_.rbegin(); it != states_.rend() && it->second.fresh; ++it) fresh_dims += it->second.dim();
  // Refactorise when asked (restored or inserted states, numerical trouble), when the reserved
  // positions are used up, and every refactor_every updates while states leave the window (to
  // reclaim the positions they held). A growing window only runs out of reserve, which is as
  // large as the window itself: it refactorises at doubling sizes.
  const bool reclaim = updates_since_rebuild_ >= options_.refactor_every && marginalized_since_rebuild_ > 0;
  if (!linear_ || rebuild_requested_ || reclaim || active_end_ + fresh_dims > size_) rebuild(summary);
  placeFreshStates(summary);
  marginalizeOutside(summary);
  dropExpiredHistory();
  optimize(summary);
  added_this_update_.clear();
  ++updates_since_rebuild_;
  return summary;
}

void IncrementalSmoother::restoreFitting(SmootherSummary& summary) {
  const GpsNanos newest = states_.rbegin()->second.time;
  while (!history_.empty() && !outside(history_.back().time, newest)) {
    Marginalization m = std::move(history_.back());
    history_.pop_back();
    if (m.prior) {
      auto p = prior_ids_.find(m.prior.get());
      if (p != prior_ids_.end()) unregisterFactor(p->second);
    }
    // The previous marginalisation's prior is usually among the factors coming back: it must be
    // found again when that marginalisation is restored in turn.
    const FactorPtr older_prior = history_.empty() ? nullptr : history_.back().prior;
    states_.emplace(m.key, makeRecord(m.key, m.time, m.value, std::move(m.manifold), false));
    for (FactorPtr& f : m.consumed) {
      const bool is_older_prior = older_prior && f == older_prior;
      const FactorId id = registerFactor(std::move(f));
      if (is_older_prior) prior_ids_[older_prior.get()] = id;
    }
    ++summary.restored;
    rebuild_requested_ = true;
  }
}

void IncrementalSmoother::rebuild(SmootherSummary& summary) {
  if (!linear_) linear_ = makeFactorization(options_.linear_solver);
  std::vector<StateKey> layout;
  std::map<StateKey, int> index;
  int newest_dim = 0;
  long fresh_dims = 0;
  for (auto& [k, s] : states_) {
    s.position = -1;
    newest_dim = s.dim();
    if (s.fresh) { fresh_dims += s.dim(); continue; }
    index[k] = static_cast<int>(layout.size());
    layout.push_back(k);
  }
  std::vector<std::pair<int, int>> edges;
  for (StateKey k : layout)
    for (const auto& [other, count] : states_.at(k).neighbors)
      if (other > k && index.count(other)) edges.emplace_back(index[k], index[other]);
  const std::vector<int> order = constrainedStateOrder(static_cast<int>(layout.size()), edges, expectedDepartures(layout));

  long position = 0;
  for (int i : order) {
    StateRecord& s = states_.at(layout[i]);
    s.position = position;
    position += s.dim();
  }
  active_end_ = position;
  // Room for the next refactor_every states, or for as many as the window holds (a growing window
  // then refactorises at doubling sizes: linear total cost).
  const long reserve_states = std::max<long>(options_.refactor_every, static_cast<long>(layout.size()));
  size_ = active_end_ + fresh_dims + reserve_states * newest_dim;
  owner_.assign(size_, nullptr);
  reach_.resize(size_);
  for (long p = 0; p < size_; ++p) reach_[p] = p;
  live_positions_.clear();
  for (StateKey k : layout) {
    StateRecord& s = states_.at(k);
    std::fill_n(owner_.begin() + s.position, s.dim(), &s);
    live_positions_.insert(s.position);
  }
  for (StateKey k : layout) refreshReach(states_.at(k));

  std::vector<const LinearizedRows*> rows;
  for (auto& [id, r] : factors_) {
    bool placed = true;
    for (StateKey k : r.factor->keys()) placed &= !states_.at(k).fresh;
    if (!placed) { r.in_system = false; continue; }
    if (r.in_system) {
      // Same linearisation as before, at new positions.
      for (size_t k = 0; k < r.factor->keys().size(); ++k) r.rows.positions[k] = states_.at(r.factor->keys()[k]).position;
    } else {
      r.rows = linearize(r);
    }
    r.in_system = true;
    rows.push_back(&r.rows);
  }
  const LinearSolveStatus status = linear_->rebuild(size_, rows);
  ++refactorizations_;
  work_.refactorized = true;
  updates_since_rebuild_ = 0;
  marginalized_since_rebuild_ = 0;
  rebuild_requested_ = false;
  if (!status.ok) {
    // Numerically singular (the states were all determined when they entered): hold every state
    // with a weak prior at its estimate, report it, and factorise again.
    summary.rank_deficiency += status.rank_deficiency;
    summary.error = status.error;
    for (StateKey k : layout) {
      StateRecord& s = states_.at(k);
      const MatX w = MatX::Identity(s.dim(), s.dim()) * std::sqrt(kRegularizationInformation);
      const FactorId id = registerFactor(std::make_shared<RegularizationFactor>(
          std::vector<StateKey>{k}, s.value, w, std::vector<StateManifold>{s.manifold}));
      FactorRecord& r = factors_.at(id);
      r.rows = linearize(r);
      r.in_system = true;
      rows.push_back(&r.rows);
    }
    const LinearSolveStatus retry = linear_->rebuild(size_, rows);
    if (!retry.ok) summary.error = "the window could not be factorised even with regularisation: " + retry.error;
  }
}

void IncrementalSmoother::placeFreshStates(SmootherSummary& summary) {
  std::vector<StateKey> fresh;
  const long begin = active_end_;
  auto first = states_.end();
  while (first != states_.begin() && std::prev(first)->second.fresh) --first;
  for (auto it = first; it != states_.end(); ++it) {
    const StateKey k = it->first;
    StateRecord& s = it->second;
    s.position = active_end_;
    s.fresh = false;
    live_positions_.insert(s.position);
    active_end_ += s.dim();
    std::fill_n(owner_.begin() + s.position, s.dim(), &s);
    fresh.push_back(k);
  }
  std::vector<const LinearizedRows*> rows;
  std::set<StateKey> touched(fresh.begin(), fresh.end());
  for (FactorId id : added_this_update_) {
    auto it = factors_.find(id);
    if (it == factors_.end() || it->second.in_system) continue;
    it->second.rows = linearize(it->second);
    it->second.in_system = true;
    rows.push_back(&it->second.rows);
    for (StateKey k : it->second.factor->keys()) touched.insert(k);
  }
  if (!rows.empty()) linear_->add(rows);
  for (StateKey k : touched) refreshReach(states_.at(k));
  if (fresh.empty()) return;
  regularizeFresh(fresh, begin, summary);
  if (!linear_->activate(begin, active_end_)) {
    summary.error = "a new state could not be placed in the factorisation; refactorised";
    rebuild(summary);
  }
}

void IncrementalSmoother::regularizeFresh(const std::vector<StateKey>& fresh, long begin, SmootherSummary& summary) {
  const MatX info = linear_->trailingInformation(begin, active_end_);
  {
    // The usual case, decided cheaply: the smallest eigenvalue is at least 1 / trace(info^-1).
    const Eigen::LDLT<MatX> ldlt(info);
    if (ldlt.info() == Eigen::Success && ldlt.isPositive() && (ldlt.vectorD().array() > 0).all()) {
      const double trace = ldlt.solve(MatX::Identity(info.rows(), info.cols())).trace();
      if (std::isfinite(trace) && trace > 0 && 1.0 / trace > kUndeterminedInformation) return;
    }
  }
  const Eigen::SelfAdjointEigenSolver<MatX> eig(info);
  const VecX& values = eig.eigenvalues();
  const double tol = std::max(kUndeterminedInformation, 1e-13 * std::max(0.0, values.maxCoeff()));
  std::vector<int> missing;
  for (int i = 0; i < values.size(); ++i)
    if (!(values(i) > tol)) missing.push_back(i);
  if (missing.empty()) return;
  MatX w(missing.size(), info.cols());
  for (size_t r = 0; r < missing.size(); ++r)
    w.row(r) = std::sqrt(kRegularizationInformation) * eig.eigenvectors().col(missing[r]).transpose();
  VecX x0(info.cols());
  std::vector<StateManifold> manifolds;
  long row = 0;
  for (StateKey k : fresh) {
    const StateRecord& f = states_.at(k);
    x0.segment(row, f.value.size()) = f.value;
    manifolds.push_back(f.manifold);
    row += f.value.size();
  }
  const FactorId id = registerFactor(std::make_shared<RegularizationFactor>(fresh, x0, w, std::move(manifolds)));
  FactorRecord& r = factors_.at(id);
  r.rows = linearize(r);
  r.in_system = true;
  linear_->add({&r.rows});
  summary.rank_deficiency += static_cast<int>(missing.size());
}

void IncrementalSmoother::marginalizeOutside(SmootherSummary& summary) {
  const GpsNanos newest = states_.rbegin()->second.time;
  while (states_.size() > 1 && outside(states_.begin()->second.time, newest)) marginalizeOldest(summary);
}

void IncrementalSmoother::marginalizeOldest(SmootherSummary& summary) {
  auto oldest = states_.begin();
  // Dropping its columns is exact only when the state is eliminated before all others.
  if (live_positions_.empty() || *live_positions_.begin() != oldest->second.position) rebuild(summary);
  const StateKey key = oldest->first;
  StateRecord& s = oldest->second;
  Marginalization m{key, s.time, s.value, s.manifold, {}, nullptr};
  std::vector<ConsumedRows> consumed;
  std::set<StateKey> neighbors;
  const std::vector<FactorId> ids = s.factors;
  for (FactorId id : ids) {
    const FactorRecord& r = factors_.at(id);
    consumed.push_back({&r.factor->keys(), &r.rows.lin});
    m.consumed.push_back(r.factor);
    for (StateKey k : r.factor->keys())
      if (k != key) neighbors.insert(k);
  }
  m.prior = schurMarginal(
      key, consumed, [&](StateKey k) -> const VecX& { return states_.at(k).lin; },
      [&](StateKey k) -> const StateManifold& { return states_.at(k).manifold; });
  linear_->dropLeading(s.position, s.position + s.dim());
  live_positions_.erase(s.position);
  std::fill_n(owner_.begin() + s.position, s.dim(), nullptr);
  departed_.push_back({key, s.time, s.value});
  for (FactorId id : ids) unregisterFactor(id);
  states_.erase(oldest);
  if (m.prior) {
    // Already in the factorisation (it is what remained of the factor); kept explicitly for
    // refactorisations.
    const FactorId id = registerFactor(m.prior);
    prior_ids_[m.prior.get()] = id;
    FactorRecord& r = factors_.at(id);
    r.rows = linearize(r);
    r.in_system = true;
  }
  for (StateKey k : neighbors) refreshReach(states_.at(k));
  history_.push_back(std::move(m));
  ++summary.marginalized;
  ++marginalized_since_rebuild_;
}

void IncrementalSmoother::dropExpiredHistory() {
  const GpsNanos newest = states_.rbegin()->second.time;
  while (!history_.empty() && secondsBetween(history_.front().time, newest) > retention_s_ + kWindowToleranceS)
    history_.pop_front();
}

// ---------------------------------------------------------------------------------------------
// Solving

void IncrementalSmoother::noteChanged(StateRecord& s, std::vector<StateRecord*>& changed, std::vector<VecX>& before) {
  if (before.size() <= changed.size()) before.emplace_back();
  before[changed.size()] = s.value;
  s.moved_index = static_cast<long>(changed.size());
  changed.push_back(&s);
}

void IncrementalSmoother::refreshOnManifold(StateRecord& s, const double* step, std::vector<StateRecord*>& changed,
                                            std::vector<VecX>& before) {
  VecX next = s.lin;
  s.manifold.retract(next, Eigen::Map<const VecX>(step, s.dim()));
  if (next == s.value) return;
  noteChanged(s, changed, before);
  s.value = std::move(next);
}

long IncrementalSmoother::refreshValues(long low, std::vector<StateRecord*>& changed, std::vector<VecX>& before) {
  // `before` keeps its vectors between calls, so refreshing the values allocates nothing.
  for (StateRecord* s : changed) s->moved_index = -1;
  changed.clear();
  const std::vector<double>& d = linear_->solution();
  StateRecord* last = nullptr;
  for (long p = low; p < active_end_; ++p) {
    StateRecord* s = owner_[p];
    if (!s || s == last) continue;
    last = s;
    const double* ds = d.data() + s->position;
    if (!s->manifold.euclidean()) {
      refreshOnManifold(*s, ds, changed, before);
      continue;
    }
    bool moved = false;
    for (int i = 0; i < s->dim() && !moved; ++i) moved = s->lin(i) + ds[i] != s->value(i);
    if (!moved) continue;
    noteChanged(*s, changed, before);
    for (int i = 0; i < s->dim(); ++i) s->value(i) = s->lin(i) + ds[i];
  }
  return static_cast<long>(changed.size());
}

double IncrementalSmoother::costOf(const std::vector<FactorId>& ids) const {
  double c = 0;
  for (FactorId id : ids) {
    auto it = factors_.find(id);
    if (it != factors_.end()) c += it->second.factor->cost(valuesOf(*it->second.factor));
  }
  return c;
}

void IncrementalSmoother::replaceRows(std::vector<std::pair<FactorId, LinearizedRows>>& replacements,
                                      SmootherSummary& summary) {
  std::vector<RowReplacement> changes;
  changes.reserve(replacements.size());
  for (auto& [id, rows] : replacements) {
    const FactorRecord& r = factors_.at(id);
    keepJacobiansIfClose(r.rows, rows);
    changes.push_back({&r.rows, &rows});
  }
  const bool ok = linear_->replace(changes);
  for (auto& [id, rows] : replacements) factors_.at(id).rows = std::move(rows);
  summary.relinearized += static_cast<int>(replacements.size());
  if (!ok) rebuild(summary);  // a downdate lost definiteness: start again from the stored rows
}

bool IncrementalSmoother::stepLowersCost(const std::vector<FactorId>& ids,
                                         const std::unordered_map<const StateRecord*, VecX>& before) const {
  // The solve minimised the linearised model m of the whole window, so the whole model fell by
  // at least q = sum |J_f (x_after - x_before)|^2 / 2 over any subset of factors. Factors whose
  // states stayed within the relinearisation threshold are linear enough by assumption; on the
  // others (ids) the cost can differ from the model. The step surely lowers the true cost when
  // their mismatch, (cost change) - (model change), stays below q.
  double mismatch = 0, bound = 0, scale = 0;
  std::vector<const VecX*> at_before, at_after;
  for (FactorId id : ids) {
    const FactorRecord& r = factors_.at(id);
    const Factor& f = *r.factor;
    at_before.clear();
    at_after.clear();
    VecX model_before = r.rows.lin.residual, model_after = r.rows.lin.residual;
    VecX moved = VecX::Zero(model_before.size());
    for (size_t k = 0; k < f.keys().size(); ++k) {
      const StateRecord& s = states_.at(f.keys()[k]);
      auto b = before.find(&s);
      const VecX& xb = b != before.end() ? b->second : s.value;
      at_before.push_back(&xb);
      at_after.push_back(&s.value);
      const MatX& j = r.rows.lin.jacobians[k];
      if (s.manifold.euclidean()) {
        model_before += j * (xb - s.lin);
        model_after += j * (s.value - s.lin);
        moved += j * (s.value - xb);
      } else {
        // The rows are linear in the tangent at s.lin.
        const VecX tangent_before = s.manifold.localCoordinates(s.lin, xb);
        const VecX tangent_after = s.manifold.localCoordinates(s.lin, s.value);
        model_before += j * tangent_before;
        model_after += j * tangent_after;
        moved += j * (tangent_after - tangent_before);
      }
    }
    // Graduated non-convexity: the step was solved with the widened loss.
    const double cost_before = r.widening > 1 ? costUnder(f, at_before, f.loss().widened(r.widening)) : f.cost(at_before);
    const double cost_after = r.widening > 1 ? costUnder(f, at_after, f.loss().widened(r.widening)) : f.cost(at_after);
    if (!std::isfinite(cost_after)) return false;
    mismatch += (cost_after - cost_before) - 0.5 * (model_after.squaredNorm() - model_before.squaredNorm());
    bound += 0.5 * moved.squaredNorm();
    scale += cost_before;
  }
  // A mismatch at the level of rounding (near convergence) is not a failed step.
  return mismatch <= bound + 1e-9 * scale + 1e-12;
}

bool IncrementalSmoother::acceptOrDamp(const std::vector<StateRecord*>& relin, const std::vector<StateRecord*>& changed,
                                       const std::vector<VecX>& before, double& lambda, SmootherSummary& summary) {
  std::set<FactorId> ids_set;
  for (const StateRecord* s : relin) ids_set.insert(s->factors.begin(), s->factors.end());
  const std::vector<FactorId> ids(ids_set.begin(), ids_set.end());
  // Where the states of those factors were before the step.
  std::unordered_map<const StateRecord*, VecX> start;
  for (FactorId id : ids)
    for (StateKey k : factors_.at(id).factor->keys()) {
      const StateRecord& s = states_.at(k);
      if (s.moved_index >= 0 && static_cast<size_t>(s.moved_index) < changed.size() && changed[s.moved_index] == &s)
        start.emplace(&s, before[s.moved_index]);
    }
  if (stepLowersCost(ids, start)) {
    lambda = std::max(lambda / 10, options_.initial_lambda);
    return true;
  }
  // The Gauss-Newton step would raise the cost: pull the relinearised states towards where they
  // were, with damping rows sqrt(lambda diag(H)) (x - x_before), until it lowers it.
  std::vector<LinearizedRows> damping(relin.size());
  while (true) {
    lambda = std::max(lambda * 10, 1e-6);
    if (lambda > 1e8) break;
    std::vector<const LinearizedRows*> rows;
    for (size_t i = 0; i < relin.size(); ++i) {
      const StateRecord& s = *relin[i];
      VecX diag = VecX::Zero(s.dim());
      for (FactorId id : s.factors) {
        const FactorRecord& r = factors_.at(id);
        for (size_t k = 0; k < r.factor->keys().size(); ++k)
          if (r.rows.positions[k] == s.position) diag += r.rows.lin.jacobians[k].colwise().squaredNorm().transpose();
      }
      const VecX scale = (lambda * diag.cwiseMax(1e-12)).cwiseSqrt();
      LinearizedRows& d = damping[i];
      d.positions = {s.position};
      d.lin.jacobians = {MatX(scale.asDiagonal())};
      // The row pulls the tangent step d at s.lin towards start: scale (d - (start [-] s.lin)).
      d.lin.residual = s.manifold.euclidean() ? VecX(scale.cwiseProduct(s.lin - start.at(relin[i])))
                                              : VecX(-scale.cwiseProduct(s.manifold.localCoordinates(s.lin, start.at(relin[i]))));
      rows.push_back(&d);
    }
    linear_->add(rows);
    std::vector<StateRecord*> moved;
    std::vector<VecX> moved_before;
    refreshValues(linear_->solve(active_end_, reach_, options_.wildfire_threshold), moved, moved_before);
    for (size_t i = 0; i < moved.size(); ++i) start.emplace(moved[i], moved_before[i]);  // no-op if known
    if (stepLowersCost(ids, start)) {
      restoreUndamped(summary);
      // Accepted: the next damping starts at a tenth of this lambda (its first try is this one
      // again), as after any accepted step. Kept here, each iteration of a nonlinear epoch damped
      // ten times more and moved ten times less than the one before, until lambda passed 1e8 and
      // the update stopped unconverged (TC strapdown: the attitude's pull on position through
      // the preintegration).
      lambda = std::max(lambda / 10, options_.initial_lambda);
      return true;
    }
    // The next trial's rows outweigh these tenfold: what their downdate leaves behind is lost in them.
    if (!linear_->remove(rows)) rebuild(summary);
  }
  // No damping helped: keep the estimate from before the step.
  for (auto& [s, v] : start) const_cast<StateRecord*>(s)->value = v;
  restoreUndamped(summary);
  return false;
}

void IncrementalSmoother::restoreUndamped(SmootherSummary& summary) {
  // Not by downdating the damping rows: that leaves rounding of their size, lambda diag(H), in the
  // factor, which swamps a weakly determined direction (the clock of a constellation without
  // satellites, known to 1e-6 / m^2 through its prior). The next solves then moved the window
  // along it by 1.3 times more every iteration, the cost hardly changing, until the states
  // overflowed. Refactorising from the stored rows gives the undamped system exactly.
  rebuild(summary);
}

void IncrementalSmoother::optimize(SmootherSummary& summary) {
  summary.initial_cost = costOf(added_this_update_);
  double lambda = options_.initial_lambda;
  std::vector<StateRecord*>& changed = changed_;
  std::vector<VecX>& before = before_;
  summary.termination = SmootherTermination::IterationLimit;  // unless the loop ends sooner
  for (int it = 0; it < options_.max_iterations; ++it) {
    const long low = linear_->solve(active_end_, reach_, options_.wildfire_threshold);
    summary.iterations = it + 1;
    refreshValues(low, changed, before);
    work_.swept_positions += active_end_ - low;
    if (it == 0) work_.moved_states = static_cast<int>(changed.size());
    bool diverged = false;
    for (const StateRecord* s : changed) diverged |= isDivergedState(s->value);
    if (diverged) {
      for (size_t i = 0; i < changed.size(); ++i) changed[i]->value = before[i];
      summary.error = "the linear solve gave a non-finite or diverging step (a state beyond 1e12); the estimate was kept";
      summary.termination = SmootherTermination::SolveFailed;
      rebuild_requested_ = true;
      break;
    }
    std::vector<StateRecord*> relin;
    for (StateRecord* s : changed)
      if (s->manifold.tangentDistance(s->lin, s->value) > options_.relinearize_threshold) relin.push_back(s);
    // A step below step_tolerance ends the update: the weights of a continuous loss (Huber,
    // Cauchy) keep changing by amounts that no longer move the estimate, and IRLS converges
    // linearly, so waiting for them to settle below reweight_tolerance costs the iteration cap.
    double step = 0;
    for (size_t i = 0; i < changed.size(); ++i)
      step = std::max(step, changed[i]->manifold.tangentDistance(before[i], changed[i]->value));
    if (relin.empty() && widened_.empty() && step < options_.step_tolerance) {
      summary.termination = SmootherTermination::Converged;
      break;
    }
    if (!relin.empty() && options_.levenberg_marquardt && !acceptOrDamp(relin, changed, before, lambda, summary)) {
      summary.termination = SmootherTermination::NoProgress;
      break;
    }

    // Factors to relinearise (on a relinearised state) or to reweight (robust, weight moved).
    std::set<FactorId> relin_ids;
    work_.relinearized_states += static_cast<int>(relin.size());
    for (StateRecord* s : relin) {
      s->lin = s->value;
      relin_ids.insert(s->factors.begin(), s->factors.end());
    }
    if (!widened_.empty()) narrowWidenedLosses(relin_ids);
    std::vector<std::pair<FactorId, LinearizedRows>> replacements;
    for (FactorId id : relin_ids) replacements.emplace_back(id, linearize(factors_.at(id)));
    if (robust_factors_ > 0) {
      std::set<FactorId> checked;
      for (StateRecord* s : changed)
        for (FactorId id : s->factors) {
          if (relin_ids.count(id) || !checked.insert(id).second) continue;
          const FactorRecord& r = factors_.at(id);
          if (r.factor->loss().kind == LossKind::None) continue;
          if (weightMoved(r, weightingAtEstimate(r))) replacements.emplace_back(id, linearize(r));
        }
    }
    if (replacements.empty()) { summary.termination = SmootherTermination::Converged; break; }
    replaceRows(replacements, summary);
  }
  summary.final_cost = costOf(added_this_update_);
  // The scratch list must not outlive the update: a state in it may be marginalised (freed)
  // before the next one.
  for (StateRecord* s : changed) s->moved_index = -1;
  changed.clear();
}

// ---------------------------------------------------------------------------------------------
// Output

std::vector<StateKey> IncrementalSmoother::activeKeys() const {
  std::vector<StateKey> keys;
  keys.reserve(states_.size());
  for (const auto& [k, s] : states_) keys.push_back(k);
  return keys;
}

StateKey IncrementalSmoother::newestKey() const {
  if (states_.empty()) throw std::logic_error("the smoother holds no state");
  return states_.rbegin()->first;
}

MatX IncrementalSmoother::marginalCovariance(StateKey key) const {
  const StateRecord& s = states_.at(key);
  if (s.fresh || s.position < 0 || !linear_)
    throw std::logic_error("state " + std::to_string(key) + " has not been solved yet: call update() first");
  return linear_->covariance(s.position, s.position + s.dim(), active_end_);
}

std::vector<DepartedState> IncrementalSmoother::takeDeparted() {
  std::vector<DepartedState> out;
  out.swap(departed_);
  return out;
}

double IncrementalSmoother::cost() const {
  double c = 0;
  for (const auto& [id, r] : factors_) c += r.factor->cost(valuesOf(*r.factor));
  return c;
}

IncrementalSmoother::Footprint IncrementalSmoother::footprint() const {
  Footprint f;
  f.states = states_.size();
  f.factors = factors_.size();
  f.retained_states = history_.size();
  for (const Marginalization& m : history_) f.retained_factors += m.consumed.size() + (m.prior ? 1 : 0);
  f.positions = size_;
  f.stored_entries = linear_ ? linear_->storedEntries() : 0;
  return f;
}

}  // namespace canyon
