#pragma once
// The odometry samples between GNSS epochs, and what an epoch takes from them: the speed at the
// epoch and the yaw rate integrated over the interval since the previous epoch. Each sample holds
// until the next (zero-order hold, as the IMU samples do).
#include <optional>
#include <string>
#include <vector>

#include "solver/measurements.h"
#include "solver/refusal.h"

namespace canyon {

struct TurnIncrement {
  double turn = 0;      // rad, integral of the yaw rate
  double variance = 0;  // rad^2, from the samples' yaw-rate variances (white noise per hold)
};

class OdometryBuffer {
 public:
  // Refuses, with the reason, a sample that is not finite, has a variance that is not positive,
  // or is not after the previous one.
  std::optional<Refusal> add(const OdometrySample& s);  // nullopt: kept

  // The newest sample at or before t, if it is at most max_age older.
  std::optional<OdometrySample> at(GpsNanos t, GpsNanos max_age) const;
  // The turn over [t0, t1]; nullopt when the samples leave a gap longer than max_gap in it.
  std::optional<TurnIncrement> turnBetween(GpsNanos t0, GpsNanos t1, GpsNanos max_gap) const;
  // Drops what no interval starting at or after `before` needs (keeps the sample holding then).
  void prune(GpsNanos before);
  bool empty() const { return samples_.empty(); }

 private:
  std::vector<OdometrySample> samples_;
};

// Why a sample cannot be used (nullopt when it can): shared by the buffer, the log and the wire.
std::optional<std::string> odometryProblem(const OdometrySample& s);

}  // namespace canyon
