#pragma once
// The IMU between two sample times as the INS integrates it: one specific force and one angular
// rate held over the interval, the means of the two bounding samples (the trapezoid rule, second
// order in the interval length). The preintegration and the mechanisation both consume these, so
// they see the same input.
#include <optional>
#include <vector>

#include "solver/measurements.h"
#include "solver/refusal.h"

namespace canyon::ins {

struct ImuInterval {
  Vec3 specific_force = Vec3::Zero();  // m/s^2, body frame
  Vec3 angular_rate = Vec3::Zero();    // rad/s, body frame
  double dt = 0;                       // s
};

struct ImuIntervals {
  std::vector<ImuInterval> intervals;  // covering [t0, t1] without gaps when refusal is empty
  std::optional<Refusal> refusal;      // why [t0, t1] cannot be integrated
};

// The intervals covering [t0, t1] from time-sorted samples. Interval ends that fall between two
// samples take the linear interpolation of the samples there. Refused: t1 <= t0, samples not
// strictly increasing in time, [t0, t1] not inside the samples' span, or two consecutive samples
// further apart than max_gap_s.
ImuIntervals intervalsBetween(const std::vector<ImuSample>& samples, GpsNanos t0, GpsNanos t1,
                              double max_gap_s = 0.1);

}  // namespace canyon::ins
