#pragma once
// The linear core of the incremental smoother: a factorisation of the whitened least-squares
// system  min_d |J d + r|^2  (normal equations J^T J d = -J^T r), kept across epochs and modified
// one factor's rows at a time. Two implementations, selected by LinearSolverKind:
//   CholeskyFactorization  CHOLMOD simplicial LDL' of J^T J, rows in/out by cholmod_updown;
//   QrFactorization        R of J from SPQR, rows folded in by Givens, out by hyperbolic rotations.
//
// Everything is in elimination positions: the caller lays its states out so that position p is
// eliminated p-th (oldest-to-leave first, newest last). A position no row touches is free. A state
// placed on free positions gets its rows added first and is then activate()d. Positions that
// precede every other occupied position can be marginalised by dropLeading(): with the oldest
// state eliminated first, what remains of the factor is exactly the factor of the marginal
// (Schur complement) system, so nothing has to be recomputed.
#include <string>
#include <vector>

#include "solver/core/linear_solve_status.h"
#include "solver/incremental/linearized_rows.h"

namespace canyon {

class LinearFactorization {
 public:
  virtual ~LinearFactorization() = default;

  // Discards the factorisation and factorises `rows` over `size` positions from scratch.
  virtual LinearSolveStatus rebuild(long size, const std::vector<const LinearizedRows*>& rows) = 0;
  // Adds rows (an update). Their positions must lie inside the factorisation.
  virtual void add(const std::vector<const LinearizedRows*>& rows) = 0;
  // Removes rows added before, with exactly the values they were added with (a downdate). False
  // when the downdate lost positive definiteness: the factorisation must then be rebuilt.
  virtual bool remove(const std::vector<const LinearizedRows*>& rows) = 0;
  // Replaces factors' rows (relinearisation, reweighting), all in one pass: the new rows go in,
  // then the old ones out; where a factor's Jacobians are identical only the right-hand side
  // changes, and those changes share one forward sweep. False as for remove().
  virtual bool replace(const std::vector<RowReplacement>& changes) = 0;

  // Information of the trailing positions [begin, end) given every other position, the newest
  // states' only coupling being to positions before begin; a placeholder does not count.
  virtual MatX trailingInformation(long begin, long end) const = 0;
  // The states on [begin, end) have their rows in: the positions stop being free. False if the
  // positions are not determined (a zero or negative pivot).
  virtual bool activate(long begin, long end) = 0;
  // Marginalises [begin, end), which must precede every other occupied position.
  virtual void dropLeading(long begin, long end) = 0;

  // Updates the solution by back-substitution from `end - 1` downward (WildfireSweep) and returns
  // the lowest position it recomputed.
  virtual long solve(long end, const std::vector<long>& reach, double threshold) = 0;
  virtual const std::vector<double>& solution() const = 0;

  // Block [begin, end) of (J^T J)^-1. `active_end` is one past the last occupied position; the
  // newest block (end == active_end) is read off the factor directly.
  virtual MatX covariance(long begin, long end, long active_end) const = 0;

  virtual long size() const = 0;
  // Numbers held by the factorisation (for bounded-memory checks).
  virtual size_t storedEntries() const = 0;
};

}  // namespace canyon
