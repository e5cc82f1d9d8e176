#include "solver/estimation/strapdown_prediction.h"

#include <cmath>

#include "solver/ins/so3.h"
#include "solver/ins/strapdown.h"

namespace canyon {
namespace {

using L = StateLayout;

// The clock bias and drift random walk, as the GNSS-only model has it.
void addClockNoise(double dt, const ProcessNoise& process, MatX& covariance) {
  for (int s = 0; s < kNumSystems; ++s) covariance(L::kClock + s, L::kClock + s) += process.clock_sigma * process.clock_sigma * dt;
  covariance(L::kClockDrift, L::kClockDrift) += process.clock_drift_sigma * process.clock_drift_sigma * dt;
}

void addBiasNoise(Coupling c, double dt, const ins::ImuNoise& noise, MatX& covariance) {
  const double qa = noise.accelBiasRandomWalk(), qg = noise.gyroBiasRandomWalk();
  covariance.diagonal().segment<3>(L::kAccelBias).array() += qa * qa * dt;
  covariance.diagonal().segment<3>(L::gyroBiasIndex(c)).array() += qg * qg * dt;
}

}  // namespace

void predictStrapdown(Coupling c, const std::vector<ins::ImuInterval>& imu, const ins::ImuNoise& noise,
                      const ProcessNoise& process, VecX& mean, MatX& covariance) {
  const int n = L::strapdownDimension(c), a = L::attitudeIndex(c), g = L::gyroBiasIndex(c);
  const double qv = noise.accelNoiseDensity(), qw = noise.gyroNoiseDensity();
  const Mat3 earth = ins::skew(ins::earthRotationEcef());
  MatX f = MatX::Zero(n, n);
  for (const ins::ImuInterval& m : imu) {
    const double dt = m.dt;
    ins::NavState s{ins::expMap(mean.segment<3>(a)), mean.segment<3>(L::kVelocity), mean.segment<3>(L::kPosition)};
    const ins::ImuBias bias{mean.segment<3>(L::kAccelBias), mean.segment<3>(g)};
    const Vec3 force = m.specific_force - bias.accel, rate = m.angular_rate - bias.gyro;

    f.block<3, 3>(L::kPosition, L::kVelocity) = Mat3::Identity();
    f.block<3, 3>(L::kVelocity, L::kVelocity) = -2 * earth;
    f.block<3, 3>(L::kVelocity, a) = -s.attitude * ins::skew(force);
    f.block<3, 3>(L::kVelocity, L::kAccelBias) = -s.attitude;
    f.block<3, 3>(a, a) = -ins::skew(rate);
    f.block<3, 3>(a, g) = -Mat3::Identity();
    if (c == Coupling::Tight)
      for (int k = 0; k < kNumSystems; ++k) f(L::kClock + k, L::kClockDrift) = 1;
    const MatX fdt = f * dt;
    MatX phi = fdt * 0.5;
    phi = fdt * phi;
    phi += fdt;
    phi.diagonal().array() += 1;
    covariance = phi * covariance * phi.transpose();
    // White force noise R n_a is isotropic in ECEF as in the body; rate noise is body frame.
    covariance.diagonal().segment<3>(L::kVelocity).array() += qv * qv * dt;
    covariance.diagonal().segment<3>(a).array() += qw * qw * dt;
    addBiasNoise(c, dt, noise, covariance);

    s = ins::mechanise(s, m, bias);
    mean.segment<3>(L::kPosition) = s.position;
    mean.segment<3>(L::kVelocity) = s.velocity;
    mean.segment<3>(a) = ins::logMap(s.attitude);
    if (c == Coupling::Tight) {
      mean.segment<kNumSystems>(L::kClock).array() += mean(L::kClockDrift) * dt;
      addClockNoise(dt, process, covariance);
    }
  }
}

void predictWithoutImu(Coupling c, double dt, const ins::ImuNoise& noise, const ProcessNoise& process, VecX& mean,
                       MatX& covariance) {
  const int n = L::strapdownDimension(c), a = L::attitudeIndex(c);
  MatX phi = MatX::Identity(n, n);
  phi.block<3, 3>(L::kPosition, L::kVelocity) = Mat3::Identity() * dt;
  if (c == Coupling::Tight)
    for (int k = 0; k < kNumSystems; ++k) phi(L::kClock + k, L::kClockDrift) = dt;
  mean = phi * mean;  // the attitude block is held (identity rows)
  covariance = phi * covariance * phi.transpose();
  covariance.diagonal().segment<3>(L::kPosition).array() += process.position_sigma * process.position_sigma * dt;
  covariance.diagonal().segment<3>(L::kVelocity).array() +=
      process.no_imu_velocity_sigma * process.no_imu_velocity_sigma * dt;
  covariance.diagonal().segment<3>(a).array() += kNoImuAttitudeSigma * kNoImuAttitudeSigma * dt;
  addBiasNoise(c, dt, noise, covariance);
  if (c == Coupling::Tight) addClockNoise(dt, process, covariance);
}

bool predictOverInterval(Coupling c, const ins::ImuIntervals& imu, double dt, const ins::ImuNoise& noise,
                         const ProcessNoise& process, VecX& mean, MatX& covariance) {
  if (imu.refusal) {
    predictWithoutImu(c, dt, noise, process, mean, covariance);
    return false;
  }
  predictStrapdown(c, imu.intervals, noise, process, mean, covariance);
  return true;
}

}  // namespace canyon
