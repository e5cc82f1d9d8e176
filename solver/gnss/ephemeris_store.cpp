#include "solver/gnss/ephemeris_store.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace canyon {

EphemerisStore::EphemerisStore(EphemerisStoreOptions options) : options_(options) {}

void EphemerisStore::add(const BroadcastEphemeris& e) {
  auto& list = by_satellite_[{index(e.system), e.prn}];
  for (auto& held : list) {
    if (held.iode == e.iode && held.toe == e.toe) {
      held = e;
      return;
    }
  }
  list.push_back(e);
  std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.toe < b.toe; });
  while (list.size() > std::max<std::size_t>(options_.per_satellite, 1)) list.erase(list.begin());
}

OrRefusal<const BroadcastEphemeris*> EphemerisStore::select(GnssSystem system, int prn, GpsNanos t) const {
  const auto it = by_satellite_.find({index(system), prn});
  if (it == by_satellite_.end()) return Refusal{RefusalCode::RejectedByModel, "no ephemeris received yet"};
  const double max_age = options_.max_age_s[index(system)];
  const BroadcastEphemeris* best = nullptr;
  bool unhealthy = false;
  for (const auto& e : it->second) {
    const double age = std::abs(secondsBetween(e.toe, t));
    if (age > max_age) continue;
    if (e.health != 0) {
      unhealthy = true;
      continue;
    }
    if (!best || age < std::abs(secondsBetween(best->toe, t))) best = &e;
  }
  if (!best)
    return Refusal{RefusalCode::RejectedByModel,
                   unhealthy ? "ephemeris marks the satellite unhealthy" : "ephemeris too old (beyond its validity)"};
  return best;
}

std::array<int, kNumSystems> EphemerisStore::satelliteCounts() const {
  std::array<int, kNumSystems> counts{};
  for (const auto& [key, list] : by_satellite_) {
    if (!list.empty()) ++counts[key.first];
  }
  return counts;
}

std::size_t EphemerisStore::size() const {
  std::size_t n = 0;
  for (const auto& [key, list] : by_satellite_) n += list.size();
  return n;
}

}  // namespace canyon
