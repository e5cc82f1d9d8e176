#pragma once
// Why an accepted epoch's estimate is degraded: what an estimator can tell from its own inputs,
// as bits of EpochResult::degraded (and of the wire's Estimate.degraded_reasons, docs/dds.md).
#include <cstdint>
#include <string>

namespace canyon {

namespace degraded {
// Tight coupling: fewer satellites used than unknowns of a snapshot fix (3 + one clock per system).
constexpr std::uint32_t kFewSatellites = 1u << 0;
// The previous used epoch is more than kGnssGapS older: the estimate rests on a long prediction.
constexpr std::uint32_t kGnssGap = 1u << 1;
// The EKF's consistency check excluded a measurement, or a robust loss weighted one below kDownWeighted.
constexpr std::uint32_t kMeasurementsRejected = 1u << 2;
// An IMU axis has repeated its value bit for bit for kStuckImuS or longer: a frozen sensor.
constexpr std::uint32_t kImuStuck = 1u << 3;
// Tight coupling: a receiver clock jump (a whole number of milliseconds) was taken out at this epoch.
constexpr std::uint32_t kClockJump = 1u << 4;
// The update failed or did not converge (EpochResult::solve_problem, converged).
constexpr std::uint32_t kSolveProblem = 1u << 5;
}  // namespace degraded

constexpr double kGnssGapS = 3.0;       // three missing epochs at 1 Hz
constexpr double kDownWeighted = 0.5;   // a robust IRLS weight below this counts as rejected
constexpr double kStuckImuS = 1.0;      // 100 identical samples at 100 Hz: no noisy sensor repeats so

// "few-satellites, gnss-gap" (empty for 0).
std::string degradedLabel(std::uint32_t reasons);

}  // namespace canyon
