#include "support/smoothed_states.h"

#include <cstring>
#include <map>

namespace canyon::test {

bool sameBits(const VecX& a, const VecX& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

double largestPositionShift(const std::vector<StateEstimate>& a, const std::vector<StateEstimate>& b) {
  std::map<GpsNanos, const StateEstimate*> by_time;
  for (const StateEstimate& s : a) by_time[s.time] = &s;
  double largest = 0;
  for (const StateEstimate& s : b) {
    const auto it = by_time.find(s.time);
    if (it == by_time.end()) continue;
    largest = std::max(largest, (it->second->state.head<3>() - s.state.head<3>()).norm());
  }
  return largest;
}

}  // namespace canyon::test
