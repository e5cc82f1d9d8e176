#pragma once
// Strapdown mechanisation in the ECEF frame (nav_state.h says why ECEF):
//   dR/dt = R [w_ib]x - [w_ie]x R
//   dv/dt = R f - 2 w_ie x v + g(p)     (g: WGS84 normal gravity, gravitation plus centrifugal)
//   dp/dt = v
// integrated per ImuInterval with the IMU held constant over it: the attitude exactly
// (R' = Exp(-w_ie dt) R Exp(w_ib dt)), velocity and position by the midpoint rule (the force at the
// interval's mean attitude, gravity at the mid position, Coriolis at the mid velocity). The
// approximations and their size at 100-400 Hz are in docs/models.md, "Strapdown INS".
#include <vector>

#include "solver/ins/imu_interval.h"
#include "solver/ins/nav_state.h"

namespace canyon::ins {

// The interval's specific force in the body frame at the interval's start: the body turns by
// w dt over the interval, and the force's mean direction is the half-way one.
Vec3 forceInStartFrame(const Vec3& specific_force, const Vec3& angular_rate, double dt);

// The state after one interval, the IMU corrected by `bias` (measured minus bias).
NavState mechanise(const NavState& state, const ImuInterval& imu, const ImuBias& bias = {});

// The state after all intervals in order.
NavState mechanise(NavState state, const std::vector<ImuInterval>& imu, const ImuBias& bias = {});

}  // namespace canyon::ins
