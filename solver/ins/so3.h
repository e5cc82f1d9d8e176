#pragma once
// Rotations on SO(3) for the strapdown INS: the exponential and logarithm maps, the right Jacobian
// and its inverse, and the retraction used to update an attitude on the manifold.
// Conventions (Forster et al. 2017, appendix): perturbations are on the right,
//   R (+) dphi = R Exp(dphi),   Exp(phi + dphi) ~ Exp(phi) Exp(Jr(phi) dphi).
#include "solver/measurements.h"

namespace canyon::ins {

// [v]x: the matrix with [v]x w = v x w.
Mat3 skew(const Vec3& v);

// Rodrigues' formula; near phi = 0 its Taylor series (exact to rounding for |phi| < 1e-5).
Mat3 expMap(const Vec3& phi);
// The rotation vector of R, with |phi| in [0, pi]. R must be a rotation (orthonormal, det +1).
Vec3 logMap(const Mat3& rotation);

// Right Jacobian of Exp and its inverse: Log(Exp(phi) Exp(d)) ~ phi + Jr(phi)^-1 d.
Mat3 rightJacobian(const Vec3& phi);
Mat3 rightJacobianInverse(const Vec3& phi);

// R Exp(dphi), re-orthonormalised so that long chains of updates stay on SO(3).
Mat3 retract(const Mat3& rotation, const Vec3& dphi);

// The nearest rotation to a matrix that is one up to rounding (polar decomposition by SVD).
Mat3 orthonormalize(const Mat3& m);

}  // namespace canyon::ins
