#pragma once
// How an update moves one state. Until the INS, every state was Euclidean and the smoothers update
// with x += dx; a rotation block (3 entries holding a rotation vector, ins/so3.h) instead moves on
// SO(3): phi (+) d = Log(Exp(phi) Exp(d)). The tangent has the dimension of the stored vector, so
// Jacobians, normal equations and marginals keep their sizes; only the update and the difference
// of two states change. The default manifold is Euclidean and does exactly x += dx, so a smoother
// that calls retract() for every state behaves as before on the Euclidean states.
#include <vector>

#include "solver/core/factor.h"

namespace canyon {

class StateManifold {
 public:
  StateManifold() = default;  // Euclidean
  // Rotation vectors at these offsets (each three entries); the rest Euclidean.
  static StateManifold withRotationsAt(std::vector<int> offsets);

  // The same manifold with each rotation entry counted `weight` times in tangentDistance (1 unless
  // set; positive and finite, else std::invalid_argument): a threshold or tolerance of t on that
  // distance then stands for t in metres and t / weight in radians.
  StateManifold withRotationWeight(double weight) const;

  bool euclidean() const { return rotation_offsets_.empty(); }
  const std::vector<int>& rotationOffsets() const { return rotation_offsets_; }

  // Throws std::invalid_argument, naming the state, when a rotation block lies beyond a state of
  // this size.
  void checkFits(long size, StateKey key) const;

  // x (+) dx. Throws std::invalid_argument when a rotation block does not fit in x or dx.
  void retract(VecX& x, const VecX& dx) const;
  // The d with x (+) d = y (for rotations with |d| < pi).
  VecX localCoordinates(const VecX& x, const VecX& y) const;
  // d localCoordinates(x, y (+) e) / de at e = 0: the identity, with Jr^-1(localCoordinates) on the
  // rotation blocks. What a factor written on x - x0 (a prior, a marginal) needs on a manifold.
  MatX localCoordinatesJacobian(const VecX& x, const VecX& y) const;
  // Largest entry of |localCoordinates(x, y)|: how far y lies from x in the tangent (the
  // relinearisation threshold's measure, rotation entries times their weight); |x - y|_inf, bit
  // for bit, on a Euclidean state.
  double tangentDistance(const VecX& x, const VecX& y) const;

 private:
  void check(const VecX& x, const VecX& dx) const;
  std::vector<int> rotation_offsets_;
  double rotation_weight_ = 1.0;
};

// Central-difference Jacobians of a factor's error with respect to the tangent of each state
// (perturbed by retraction), for tests. manifolds has one entry per key.
std::vector<MatX> numericalJacobians(const Factor& f, const std::vector<const VecX*>& states,
                                     const std::vector<StateManifold>& manifolds, double step = 1e-6);

}  // namespace canyon
