#pragma once
// Static coarse alignment from a standstill: roll and pitch from the mean specific force (at rest
// the accelerometer measures the reaction to gravity, straight up), the gyro bias as the mean
// angular rate minus the Earth's rotation seen in the body frame. Heading is not observable this
// way with a MEMS gyro (the Earth's horizontal rate, 14 deg/h at the equator, is below its bias),
// so it is an input: from GNSS velocity once moving, or a documented guess. A wrong heading moves
// up to omega_e cos(latitude) of Earth rate between the horizontal gyro-bias axes.
// Body axes x forward, y left, z up; R_LB = Rz(heading) Ry(pitch) Rx(roll), body -> local ENU.
#include <optional>
#include <vector>

#include "solver/ins/nav_state.h"
#include "solver/refusal.h"

namespace canyon::ins {

struct StaticAlignmentOptions {
  int min_samples = 100;               // 1 s at 100 Hz
  double max_force_spread = 0.3;       // m/s^2, per-axis standard deviation of the specific force
  double max_rate_spread = 0.02;       // rad/s, per-axis standard deviation of the angular rate
  double max_gravity_mismatch = 0.5;   // m/s^2, | |mean force| - |normal gravity| |
};

struct StaticAlignment {
  double roll = 0, pitch = 0, heading = 0;  // rad (heading: the one given, from east towards north)
  Mat3 attitude = Mat3::Identity();         // R_EB, body -> ECEF
  Vec3 gyro_bias = Vec3::Zero();            // rad/s, body frame
  Vec3 mean_force = Vec3::Zero();           // m/s^2, body frame
  int samples = 0;
};

struct StaticAlignmentResult {
  std::optional<StaticAlignment> alignment;
  std::optional<Refusal> refusal;  // why the samples cannot align (too few, moving, not gravity)
};

// Aligns on samples taken at rest at `position` (ECEF) with the given heading (rad, yaw of the
// body x axis from east, counter-clockwise about up, as R_LB above).
StaticAlignmentResult alignStatic(const std::vector<ImuSample>& at_rest, const Vec3& position, double heading,
                                  const StaticAlignmentOptions& options = {});

// R_LB = Rz(heading) Ry(pitch) Rx(roll) (body -> local ENU).
Mat3 localAttitude(double roll, double pitch, double heading);

}  // namespace canyon::ins
