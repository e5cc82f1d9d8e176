#pragma once
// StuckImuDetector: tells a frozen IMU axis from a live one. A real sensor's noise changes every
// sample's value; an axis that repeats the very same bits for kStuckImuS (degraded.h) is stuck.
#include <array>

#include "solver/measurements.h"

namespace canyon {

class StuckImuDetector {
 public:
  void add(const ImuSample& sample);
  // Some axis has held one value for kStuckImuS or more, up to the newest sample.
  bool stuck() const;

 private:
  std::array<double, 6> value_{};
  std::array<GpsNanos, 6> since_{};  // when each axis took its current value
  GpsNanos newest_ = 0;
  bool any_ = false;
};

}  // namespace canyon
