#include "solver/estimation/degraded.h"

#include <utility>

namespace canyon {

std::string degradedLabel(std::uint32_t reasons) {
  constexpr std::pair<std::uint32_t, const char*> kNames[] = {
      {degraded::kFewSatellites, "few-satellites"}, {degraded::kGnssGap, "gnss-gap"},
      {degraded::kMeasurementsRejected, "measurements-rejected"}, {degraded::kImuStuck, "imu-stuck"},
      {degraded::kClockJump, "clock-jump"}, {degraded::kSolveProblem, "solve-problem"}};
  std::string out;
  for (const auto& [bit, name] : kNames)
    if (reasons & bit) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

}  // namespace canyon
