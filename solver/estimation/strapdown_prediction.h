#pragma once
// The error-state EKF's prediction of a strapdown state [X V Ba (clocks drift) phi Bg]
// (core/state_layout.h) over the IMU intervals between two epochs (docs/models.md, "Error-state
// EKF"). The mean moves by the ECEF mechanisation (ins/strapdown.h); the error state
// dx = [dp dv dba (dclk ddrift) dphi dbg], with the attitude error on the right (R = R^ Exp(dphi)),
// follows, per interval and linearised at its start,
//   dp' = dv
//   dv' = -2 [w_ie]x dv - R^ [f^]x dphi - R^ dba + R^ n_a
//   dphi' = -[w^]x dphi - dbg + n_g           (the Earth-rate terms cancel on the right)
//   dba' = n_ba, dbg' = n_bg, dclk' = ddrift + n_clk, ddrift' = n_drift
// with f^, w^ the bias-corrected force and rate and the noise densities of ins::ImuNoise. The
// gravity gradient (Schuler, a 84-minute period) is left out: over a 60 s outage it changes a
// position error by under 1 %. Each interval's transition is I + F dt + (F dt)^2 / 2.
#include <vector>

#include "solver/core/estimator_options.h"
#include "solver/core/state_layout.h"
#include "solver/ins/imu_interval.h"

namespace canyon {

// Predicts mean and covariance over the intervals in order.
void predictStrapdown(Coupling coupling, const std::vector<ins::ImuInterval>& imu, const ins::ImuNoise& noise,
                      const ProcessNoise& process, VecX& mean, MatX& covariance);

// No usable IMU over dt seconds: constant velocity (as the GNSS-only model: position and velocity
// noise of ProcessNoise, no_imu_velocity_sigma), attitude and biases held, the attitude's
// uncertainty growing by no_imu_attitude_sigma (the vehicle turns unseen).
void predictWithoutImu(Coupling coupling, double dt, const ins::ImuNoise& noise, const ProcessNoise& process,
                       VecX& mean, MatX& covariance);
constexpr double kNoImuAttitudeSigma = 0.1;  // rad/sqrt(s): a car turns 90 degrees in a few seconds

// Over the IMU intervals (Estimator::strapdownIntervals), or without the IMU over dt seconds when
// they were refused. Returns whether the IMU was used.
bool predictOverInterval(Coupling coupling, const ins::ImuIntervals& imu, double dt, const ins::ImuNoise& noise,
                         const ProcessNoise& process, VecX& mean, MatX& covariance);

}  // namespace canyon
