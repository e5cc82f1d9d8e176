#include "solver/ins/strapdown.h"

#include "solver/geodesy.h"
#include "solver/ins/so3.h"

namespace canyon::ins {

Vec3 earthRotationEcef() { return Vec3(0, 0, kEarthRotationRate); }

Vec3 forceInStartFrame(const Vec3& specific_force, const Vec3& angular_rate, double dt) {
  return expMap(0.5 * dt * angular_rate) * specific_force;
}

NavState mechanise(const NavState& s, const ImuInterval& imu, const ImuBias& bias) {
  const Vec3 w = earthRotationEcef();
  const double dt = imu.dt;
  const Vec3 rate = imu.angular_rate - bias.gyro;
  // The force at the interval's mean attitude: the body's turn and the Earth's half-way.
  const Vec3 force = expMap(-0.5 * dt * w) * s.attitude * forceInStartFrame(imu.specific_force - bias.accel, rate, dt);
  const Vec3 gravity = normalGravityEcef(s.position + 0.5 * dt * s.velocity);
  const Vec3 first_guess = force + gravity - 2 * w.cross(s.velocity);
  const Vec3 mid_velocity = s.velocity + 0.5 * dt * first_guess;
  const Vec3 acceleration = force + gravity - 2 * w.cross(mid_velocity);
  NavState out;
  out.attitude = orthonormalize(expMap(-dt * w) * s.attitude * expMap(dt * rate));
  out.velocity = s.velocity + dt * acceleration;
  out.position = s.position + dt * s.velocity + 0.5 * dt * dt * acceleration;
  return out;
}

NavState mechanise(NavState state, const std::vector<ImuInterval>& imu, const ImuBias& bias) {
  for (const ImuInterval& m : imu) state = mechanise(state, m, bias);
  return state;
}

}  // namespace canyon::ins
