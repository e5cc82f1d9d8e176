#include "solver/ins/imu_preintegration.h"

#include "solver/geodesy.h"
#include "solver/ins/so3.h"
#include "solver/ins/strapdown.h"

namespace canyon::ins {

ImuPreintegration::ImuPreintegration(const ImuBias& bias, const ImuNoise& noise) : bias_(bias) {
  noise.validate();
  accel_density_ = noise.accelNoiseDensity();
  gyro_density_ = noise.gyroNoiseDensity();
}

void ImuPreintegration::add(const ImuInterval& imu) {
  const double dt = imu.dt;
  if (!(dt > 0)) return;  // an empty interval adds nothing
  const Vec3 rate = imu.angular_rate - bias_.gyro;
  const Vec3 force = imu.specific_force - bias_.accel;
  const Mat3 half_turn = expMap(0.5 * dt * rate);
  const Vec3 a = half_turn * force;  // forceInStartFrame(force, rate, dt)
  const Mat3 step = expMap(dt * rate);
  const Mat3 step_jacobian = rightJacobian(dt * rate);
  const Mat3& r = deltas_.rotation;
  const Mat3 r_a = r * skew(a);
  // How the start-frame force moves with the biases (the half turn depends on the gyro bias).
  const Mat3 a_by_accel = -half_turn;
  const Mat3 a_by_gyro = half_turn * skew(force) * rightJacobian(0.5 * dt * rate) * (0.5 * dt);

  // Covariance of [rotation, velocity, position] errors (Forster et al. (62)-(63)).
  Mat9 a_matrix = Mat9::Identity();
  a_matrix.block<3, 3>(0, 0) = step.transpose();
  a_matrix.block<3, 3>(3, 0) = -r_a * dt;
  a_matrix.block<3, 3>(6, 0) = -0.5 * r_a * dt * dt;
  a_matrix.block<3, 3>(6, 3) = Mat3::Identity() * dt;
  Eigen::Matrix<double, 9, 3> by_gyro = Eigen::Matrix<double, 9, 3>::Zero(), by_accel = by_gyro;
  by_gyro.block<3, 3>(0, 0) = step_jacobian * dt;
  by_accel.block<3, 3>(3, 0) = r * half_turn * dt;
  by_accel.block<3, 3>(6, 0) = 0.5 * r * half_turn * dt * dt;
  // Discrete white noise of a density q over dt has variance q^2 / dt.
  covariance_ = a_matrix * covariance_ * a_matrix.transpose() +
                by_gyro * by_gyro.transpose() * (gyro_density_ * gyro_density_ / dt) +
                by_accel * by_accel.transpose() * (accel_density_ * accel_density_ / dt);

  // Bias Jacobians (Forster et al., appendix B), before the deltas they depend on move on.
  const Mat3 v_gyro_step = (-r_a * rotation_gyro_ + r * a_by_gyro) * dt;
  position_accel_ += velocity_accel_ * dt + 0.5 * r * a_by_accel * dt * dt;
  position_gyro_ += velocity_gyro_ * dt + 0.5 * v_gyro_step * dt;
  velocity_accel_ += r * a_by_accel * dt;
  velocity_gyro_ += v_gyro_step;
  rotation_gyro_ = step.transpose() * rotation_gyro_ - step_jacobian * dt;

  deltas_.position += deltas_.velocity * dt + 0.5 * r * a * dt * dt;
  deltas_.velocity += r * a * dt;
  deltas_.rotation = orthonormalize(r * step);
  dt_ += dt;
}

void ImuPreintegration::add(const std::vector<ImuInterval>& imu) {
  for (const ImuInterval& m : imu) add(m);
}

PreintegratedDeltas ImuPreintegration::corrected(const ImuBias& bias) const {
  const Vec3 d_accel = bias.accel - bias_.accel, d_gyro = bias.gyro - bias_.gyro;
  PreintegratedDeltas out;
  out.rotation = deltas_.rotation * expMap(rotation_gyro_ * d_gyro);
  out.velocity = deltas_.velocity + velocity_accel_ * d_accel + velocity_gyro_ * d_gyro;
  out.position = deltas_.position + position_accel_ * d_accel + position_gyro_ * d_gyro;
  return out;
}

Vec3 gravitationEcef(const Vec3& position) {
  const Vec3 w = earthRotationEcef();
  // Normal gravity = gravitation + centrifugal, and the centrifugal acceleration is -w x (w x p).
  return normalGravityEcef(position) + w.cross(w.cross(position));
}

EarthTerms earthTerms(double dt, const Vec3& gravitation) {
  const Vec3 w = earthRotationEcef();
  const Mat3 k = skew(w);
  // Series of the integrals of Exp(w t); the next terms are (w dt)^2 ~ 5e-9 of these at 1 s.
  EarthTerms out;
  out.rotation = expMap(dt * w);
  out.gravity_velocity = (dt * Mat3::Identity() + 0.5 * dt * dt * k) * gravitation;
  out.gravity_position = (0.5 * dt * dt * Mat3::Identity() + dt * dt * dt / 6.0 * k) * gravitation;
  return out;
}

NavState predict(const NavState& i, const ImuPreintegration& pim, const ImuBias& bias, const Vec3& gravitation) {
  const Vec3 w = earthRotationEcef();
  const double dt = pim.dt();
  const EarthTerms earth = earthTerms(dt, gravitation);
  const PreintegratedDeltas d = pim.corrected(bias);
  const Vec3 inertial_velocity = i.velocity + w.cross(i.position);
  NavState j;
  j.attitude = orthonormalize(earth.rotation.transpose() * i.attitude * d.rotation);
  j.position = earth.rotation.transpose() *
               (i.position + inertial_velocity * dt + earth.gravity_position + i.attitude * d.position);
  j.velocity = earth.rotation.transpose() * (inertial_velocity + earth.gravity_velocity + i.attitude * d.velocity) -
               w.cross(j.position);
  return j;
}

}  // namespace canyon::ins
