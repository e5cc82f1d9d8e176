#include "solver/core/state_manifold.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "solver/ins/so3.h"

namespace canyon {

StateManifold StateManifold::withRotationsAt(std::vector<int> offsets) {
  std::sort(offsets.begin(), offsets.end());
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    if (offsets[k] < 0 || (k > 0 && offsets[k] < offsets[k - 1] + 3))
      throw std::invalid_argument("rotation blocks must start at offsets >= 0 and not overlap");
  }
  StateManifold m;
  m.rotation_offsets_ = std::move(offsets);
  return m;
}

void StateManifold::check(const VecX& x, const VecX& dx) const {
  if (x.size() != dx.size()) throw std::invalid_argument("a state and its update differ in size");
  if (!euclidean() && rotation_offsets_.back() + 3 > x.size())
    throw std::invalid_argument("a rotation block of the state manifold lies beyond the state");
}

void StateManifold::checkFits(long size, StateKey key) const {
  if (!euclidean() && rotation_offsets_.back() + 3 > size)
    throw std::invalid_argument("state " + std::to_string(key) + ": a rotation block at entry " + std::to_string(rotation_offsets_.back()) +
                                " does not fit a state of " + std::to_string(size) + " entries");
}

void StateManifold::retract(VecX& x, const VecX& dx) const {
  check(x, dx);
  if (euclidean()) {
    x += dx;
    return;
  }
  // Rotation entries are overwritten below; adding first keeps the Euclidean path one expression.
  const VecX before = x;
  x += dx;
  for (int o : rotation_offsets_) {
    const Vec3 phi = before.segment<3>(o), d = dx.segment<3>(o);
    x.segment<3>(o) = ins::logMap(ins::expMap(phi) * ins::expMap(d));
  }
}

VecX StateManifold::localCoordinates(const VecX& x, const VecX& y) const {
  check(x, y);
  VecX d = y - x;
  for (int o : rotation_offsets_) {
    const Vec3 a = x.segment<3>(o), b = y.segment<3>(o);
    d.segment<3>(o) = ins::logMap(ins::expMap(a).transpose() * ins::expMap(b));
  }
  return d;
}

MatX StateManifold::localCoordinatesJacobian(const VecX& x, const VecX& y) const {
  check(x, y);
  MatX j = MatX::Identity(x.size(), x.size());
  for (int o : rotation_offsets_) {
    const Vec3 a = x.segment<3>(o), b = y.segment<3>(o);
    j.block<3, 3>(o, o) = ins::rightJacobianInverse(ins::logMap(ins::expMap(a).transpose() * ins::expMap(b)));
  }
  return j;
}

StateManifold StateManifold::withRotationWeight(double weight) const {
  if (!(weight > 0) || !std::isfinite(weight))
    throw std::invalid_argument("state manifold: the rotation weight must be finite and positive");
  StateManifold out = *this;
  out.rotation_weight_ = weight;
  return out;
}

double StateManifold::tangentDistance(const VecX& x, const VecX& y) const {
  if (x.size() == 0) return 0.0;
  if (euclidean()) return (x - y).lpNorm<Eigen::Infinity>();
  VecX d = localCoordinates(x, y);
  if (rotation_weight_ != 1.0)
    for (int o : rotation_offsets_) d.segment<3>(o) *= rotation_weight_;
  return d.lpNorm<Eigen::Infinity>();
}

std::vector<MatX> numericalJacobians(const Factor& f, const std::vector<const VecX*>& states,
                                     const std::vector<StateManifold>& manifolds, double step) {
  if (manifolds.size() != states.size()) throw std::invalid_argument("one manifold per state is needed");
  std::vector<VecX> copies;
  for (const VecX* s : states) copies.push_back(*s);
  std::vector<const VecX*> ptrs;
  for (const VecX& c : copies) ptrs.push_back(&c);
  std::vector<MatX> out;
  VecX plus, minus;
  for (size_t k = 0; k < copies.size(); ++k) {
    const VecX x0 = copies[k];
    const auto& rotations = manifolds[k].rotationOffsets();
    MatX j(f.residualDimension(), x0.size());
    for (int i = 0; i < x0.size(); ++i) {
      const bool rotation =
          std::any_of(rotations.begin(), rotations.end(), [i](int o) { return i >= o && i < o + 3; });
      // As numericalJacobians in factor.h: a floor well above ECEF rounding; radians need none.
      const double h = rotation ? step * 100 : step * std::max(100.0, std::abs(x0[i]));
      VecX dx = VecX::Zero(x0.size());
      dx[i] = h;
      manifolds[k].retract(copies[k], dx);
      f.evaluate(ptrs, plus, nullptr);
      copies[k] = x0;
      manifolds[k].retract(copies[k], -dx);
      f.evaluate(ptrs, minus, nullptr);
      copies[k] = x0;
      j.col(i) = (plus - minus) / (2 * h);
    }
    out.push_back(j);
  }
  return out;
}

}  // namespace canyon
