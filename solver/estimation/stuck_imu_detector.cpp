#include "solver/estimation/stuck_imu_detector.h"

#include "solver/estimation/degraded.h"

namespace canyon {

void StuckImuDetector::add(const ImuSample& s) {
  for (int i = 0; i < 6; ++i) {
    const double v = i < 3 ? s.specific_force[i] : s.angular_rate[i - 3];
    if (!any_ || v != value_[i]) {
      value_[i] = v;
      since_[i] = s.time;
    }
  }
  newest_ = s.time;
  any_ = true;
}

bool StuckImuDetector::stuck() const {
  if (!any_) return false;
  for (GpsNanos since : since_)
    if (toSeconds(newest_ - since) >= kStuckImuS) return true;
  return false;
}

}  // namespace canyon
