// The two linear cores of the incremental smoother hold the exact least-squares solution while
// rows come and go: after any sequence of additions, removals, replacements, placements and
// marginalisations, their solution equals a dense solve of the same system, and their
// covariance blocks equal the dense inverse.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <memory>
#include <random>

#include "solver/incremental/cholesky_factorization.h"
#include "solver/incremental/qr_factorization.h"
#include "solver/incremental/triangular_rows.h"

namespace canyon {
namespace {

constexpr int kDim = 3;

// A chain of states of kDim positions each: unary rows on a state, binary rows joining neighbours.
struct Chain {
  std::mt19937_64 rng{11};
  LinearizedRows unary(int state) {
    std::normal_distribution<double> n(0, 1);
    LinearizedRows r;
    r.positions = {state * kDim};
    r.lin.jacobians = {MatX::NullaryExpr(2, kDim, [&] { return n(rng); })};
    r.lin.residual = VecX::NullaryExpr(2, [&] { return n(rng); });
    return r;
  }
  LinearizedRows binary(int state) {
    std::normal_distribution<double> n(0, 1);
    LinearizedRows r;
    r.positions = {state * kDim, (state + 1) * kDim};
    r.lin.jacobians = {MatX::NullaryExpr(kDim, kDim, [&] { return n(rng); }), 2.0 * MatX::Identity(kDim, kDim)};
    r.lin.residual = VecX::NullaryExpr(kDim, [&] { return n(rng); });
    return r;
  }
};

// Dense normal equations of the rows over the first `n` positions.
void dense(const std::vector<const LinearizedRows*>& rows, long n, MatX& h, VecX& b) {
  h = MatX::Zero(n, n);
  b = VecX::Zero(n);
  for (const LinearizedRows* r : rows)
    for (size_t a = 0; a < r->positions.size(); ++a) {
      const MatX& ja = r->lin.jacobians[a];
      b.segment(r->positions[a], ja.cols()) -= ja.transpose() * r->lin.residual;
      for (size_t c = 0; c < r->positions.size(); ++c)
        h.block(r->positions[a], r->positions[c], ja.cols(), r->lin.jacobians[c].cols()) +=
            ja.transpose() * r->lin.jacobians[c];
    }
}

std::vector<long> chainReach(long size) {
  std::vector<long> reach(size);
  for (long p = 0; p < size; ++p) reach[p] = std::max(0L, (p / kDim - 1) * kDim);
  return reach;
}

// A chain of `states` states: two unary rows on the first, then a binary row to each next state
// and a unary row on it.
std::vector<LinearizedRows> measuredChain(Chain& chain, int states) {
  std::vector<LinearizedRows> rows;
  rows.push_back(chain.unary(0));
  rows.push_back(chain.unary(0));
  for (int s = 0; s + 1 < states; ++s) {
    rows.push_back(chain.binary(s));
    rows.push_back(chain.unary(s + 1));
  }
  return rows;
}

std::unique_ptr<LinearFactorization> make(bool qr) {
  if (qr) return std::make_unique<QrFactorization>();
  return std::make_unique<CholeskyFactorization>();
}

class Factorizations : public ::testing::TestWithParam<bool> {};

TEST_P(Factorizations, RowUpdatesKeepTheExactSolution) {
  Chain chain;
  const int states = 8;
  const long size = (states + 2) * kDim;  // two free states at the end
  std::vector<LinearizedRows> rows = measuredChain(chain, states);
  std::vector<const LinearizedRows*> in;
  for (const auto& r : rows) in.push_back(&r);
  auto f = make(GetParam());
  ASSERT_TRUE(f->rebuild(size, in).ok);

  // A new state on the free positions: a binary row to the newest, a unary row, then placement.
  LinearizedRows join = chain.binary(states - 1), measure = chain.unary(states);
  f->add({&join, &measure});
  ASSERT_TRUE(f->activate(states * kDim, (states + 1) * kDim));
  in.push_back(&join);
  in.push_back(&measure);
  const long end = (states + 1) * kDim;

  // Relinearise two factors: one with a new Jacobian, one with only a new right-hand side.
  LinearizedRows moved = rows[3], shifted = rows[6];
  moved.lin.jacobians[0] *= 1.5;
  moved.lin.residual(1) += 0.7;
  shifted.lin.residual(0) -= 2.0;
  ASSERT_TRUE(f->replace({{&rows[3], &moved}, {&rows[6], &shifted}}));
  in[3] = &moved;
  in[6] = &shifted;
  // Take one measurement out again.
  ASSERT_TRUE(f->remove({&rows[4]}));
  in.erase(in.begin() + 4);

  f->solve(end, chainReach(size), 0.0);
  MatX h;
  VecX b;
  dense(in, end, h, b);
  const VecX exact = h.ldlt().solve(b);
  for (long p = 0; p < end; ++p) EXPECT_NEAR(f->solution()[p], exact(p), 1e-9) << "position " << p;

  const MatX cov = h.inverse();
  const MatX newest = f->covariance(states * kDim, end, end);
  const MatX middle = f->covariance(3 * kDim, 4 * kDim, end);
  EXPECT_LT((newest - cov.block(states * kDim, states * kDim, kDim, kDim)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((middle - cov.block(3 * kDim, 3 * kDim, kDim, kDim)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_P(Factorizations, DroppingTheLeadingStateIsExactMarginalisation) {
  Chain chain;
  const int states = 6;
  const long size = states * kDim;
  std::vector<LinearizedRows> rows = measuredChain(chain, states);
  std::vector<const LinearizedRows*> in;
  for (const auto& r : rows) in.push_back(&r);
  auto f = make(GetParam());
  ASSERT_TRUE(f->rebuild(size, in).ok);
  f->dropLeading(0, kDim);
  f->solve(size, chainReach(size), 0.0);

  // The marginal over states 1.. is the Schur complement of state 0: its solution is the tail of
  // the joint solution, and its covariance the tail of the joint covariance.
  MatX h;
  VecX b;
  dense(in, size, h, b);
  const VecX exact = h.ldlt().solve(b);
  for (long p = kDim; p < size; ++p) EXPECT_NEAR(f->solution()[p], exact(p), 1e-9);
  const MatX cov = h.inverse();
  EXPECT_LT((f->covariance(kDim, 2 * kDim, size) - cov.block(kDim, kDim, kDim, kDim)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_P(Factorizations, WildfireSolutionStaysWithinItsThreshold) {
  // A random walk (unit steps) measured at every state: a change at the end fades backwards.
  Chain chain;
  const int states = 40;
  const long size = states * kDim;
  std::vector<LinearizedRows> rows;
  for (int s = 0; s < states; ++s) {
    LinearizedRows m = chain.unary(s);
    m.lin.jacobians[0] = 2.0 * MatX::Identity(kDim, kDim);
    m.lin.residual = VecX::Constant(kDim, 0.1 * s);
    rows.push_back(m);
    if (s + 1 < states) {
      LinearizedRows step = chain.binary(s);
      step.lin.jacobians = {-MatX::Identity(kDim, kDim), MatX::Identity(kDim, kDim)};
      rows.push_back(step);
    }
  }
  std::vector<const LinearizedRows*> in;
  for (const auto& r : rows) in.push_back(&r);
  auto f = make(GetParam());
  ASSERT_TRUE(f->rebuild(size, in).ok);
  const auto reach = chainReach(size);
  f->solve(size, reach, 0.0);
  // A small change at the newest state: the sweep stops early but stays close to the exact answer.
  LinearizedRows nudged = rows.back();
  nudged.lin.residual(0) += 1e-3;
  ASSERT_TRUE(f->replace({{&rows.back(), &nudged}}));
  in.back() = &nudged;
  const long low = f->solve(size, reach, 1e-6);
  EXPECT_GT(low, 0) << "the sweep should not have needed to reach the oldest state";
  MatX h;
  VecX b;
  dense(in, size, h, b);
  const VecX exact = h.ldlt().solve(b);
  for (long p = 0; p < size; ++p) EXPECT_NEAR(f->solution()[p], exact(p), 1e-5) << "position " << p;
}

INSTANTIATE_TEST_SUITE_P(CholeskyAndQr, Factorizations, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "QR" : "Cholesky"; });

TEST(TriangularRows, GivensFoldAndHyperbolicUnfoldKeepRTransposeR) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 1);
  std::uniform_int_distribution<int> start(0, 9);
  const int size = 12;
  TriangularRows r;
  r.reset(size);
  MatX h = MatX::Zero(size, size);
  VecX g = VecX::Zero(size);
  std::vector<std::pair<std::vector<TriangularRows::Entry>, double>> folded;
  auto apply = [&](const std::vector<TriangularRows::Entry>& a, double beta, double sign) {
    VecX v = VecX::Zero(size);
    for (const auto& [p, x] : a) v(p) = x;
    h += sign * v * v.transpose();
    g += sign * v * beta;
  };
  for (int step = 0; step < 120; ++step) {
    if (step < 30 || step % 3 != 0) {
      std::vector<TriangularRows::Entry> a;
      const int s = start(rng);
      for (int p = s; p < std::min(size, s + 4); ++p) a.emplace_back(p, n(rng));
      const double beta = n(rng);
      r.fold(a, beta);
      apply(a, beta, 1.0);
      folded.emplace_back(a, beta);
    } else {
      const auto [a, beta] = folded.front();
      folded.erase(folded.begin());
      ASSERT_TRUE(r.unfold(a, beta));
      apply(a, beta, -1.0);
    }
  }
  MatX rm = MatX::Zero(size, size);
  VecX c(size);
  for (int p = 0; p < size; ++p) {
    for (const auto& [col, v] : r.row(p)) rm(p, col) = v;
    c(p) = r.rhs(p);
  }
  EXPECT_LT((rm.transpose() * rm - h).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((rm.transpose() * c - g).cwiseAbs().maxCoeff(), 1e-9);
  for (int p = 0; p < size; ++p) EXPECT_GT(r.diagonal(p), 0.0);
}

TEST(TriangularRows, UnfoldRefusesToRemoveMoreThanWasFolded) {
  TriangularRows r;
  r.reset(2);
  r.fold({{0, 1.0}, {1, 0.5}}, 1.0);
  EXPECT_FALSE(r.unfold({{0, 2.0}}, 0.0));
}

}  // namespace
}  // namespace canyon
