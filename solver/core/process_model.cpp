#include "solver/core/process_model.h"

#include <cmath>

#include "solver/geodesy.h"

namespace canyon {

ProcessModel makeProcessModel(Coupling coupling, const ImuIncrement& imu, const Vec3& previous_position,
                              const ProcessNoise& noise) {
  using L = StateLayout;
  const int n = L::dimension(coupling);
  const double dt = imu.dt;
  ProcessModel m;
  m.F = MatX::Identity(n, n);
  m.u = VecX::Zero(n);
  m.sigmas = VecX::Zero(n);
  m.F.block<3, 3>(L::kPosition, L::kVelocity) = Mat3::Identity() * dt;

  if (imu.valid) {
    const Mat3 r_gl = enuToEcefRotation(previous_position);
    const Vec3 g = normalGravityEcef(previous_position);
    m.u.segment<3>(L::kPosition) = r_gl * imu.pos_force + 0.5 * g * dt * dt;
    m.u.segment<3>(L::kVelocity) = r_gl * imu.vel_force + g * dt;
    m.F.block<3, 3>(L::kPosition, L::kAccelBias) = -r_gl * imu.pos_rotation;
    m.F.block<3, 3>(L::kVelocity, L::kAccelBias) = -r_gl * imu.vel_rotation;
    m.used_imu = true;
  }
  const double sq = std::sqrt(std::max(dt, 1e-9));
  m.sigmas.segment<3>(L::kPosition).setConstant(noise.position_sigma * sq);
  m.sigmas.segment<3>(L::kVelocity).setConstant((imu.valid ? noise.ins_velocity_sigma : noise.no_imu_velocity_sigma) * sq);
  m.sigmas.segment<3>(L::kAccelBias).setConstant(noise.accel_bias_sigma * sq);
  if (coupling == Coupling::Tight) {
    for (int s = 0; s < kNumSystems; ++s) m.F(L::kClock + s, L::kClockDrift) = dt;
    m.sigmas.segment<kNumSystems>(L::kClock).setConstant(noise.clock_sigma * sq);
    m.sigmas(L::kClockDrift) = noise.clock_drift_sigma * sq;
  }
  return m;
}

}  // namespace canyon
