#pragma once
// How the strapdown INS aligns before its first state (imu.alignment; docs/models.md, "Alignment"):
// what makes a standstill, how far and how fast the GNSS track must move before its direction is
// taken as the heading, and the sigmas the first state starts with. The defaults suit a car; a
// walker needs a longer heading baseline (a pedestrian covers about 5 m in the default 5 s, less
// than four sigmas of two phone-grade fixes).
#include "solver/ins/static_alignment.h"

namespace canyon {

struct StrapdownAlignmentOptions {
  double standstill_s = 1.0;       // s of IMU at rest that make a standstill
  double max_force_drift = 0.05;   // m/s^2 the mean force may move in a standstill (5 mrad of tilt)
  double heading_baseline_s = 5.0; // s of GNSS track the heading is taken over (at most)
  double min_speed = 1.0;          // m/s over the baseline: slower is not taken as moving
  double min_distance = 5.0;       // m travelled over the baseline, and at least
  double min_distance_sigmas = 4;  // this many sigmas of the two positions' difference
  double level_sigma_rest = 0.02;      // rad, roll and pitch from a standstill (road slope, mounting)
  double level_sigma_unknown = 0.2;    // rad, roll and pitch without a standstill (taken level)
  double gyro_bias_sigma_rest = 2e-4;  // rad/s, the gyro bias from a standstill (its noise, Earth rate)
  double gyro_bias_sigma_unknown = 0.01;  // rad/s, without one (a consumer MEMS turn-on bias)
  double min_heading_sigma = 0.05;     // rad, the track is not the body axis exactly (crab, slip)
  ins::StaticAlignmentOptions rest;
};

}  // namespace canyon
