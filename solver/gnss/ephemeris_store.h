#pragma once
// The broadcast ephemerides received so far, per satellite, and the choice of the one to use at
// a given time: healthy, with its toe nearest to that time and no farther than the system's
// validity span. A bounded number of ephemerides is kept per satellite (oldest dropped).
#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "solver/gnss/gnss_ephemeris.h"
#include "solver/or_refusal.h"

namespace canyon {

struct EphemerisStoreOptions {
  // Largest |t - toe| at which an ephemeris is used, s, per system (GPS, GLONASS, Galileo,
  // BeiDou). GPS ephemerides are fitted over 4 h around toe (2 h each side); Galileo I/NAV over
  // 4 h; BeiDou D1 is refreshed every hour: 2 h keeps a missed update usable.
  std::array<double, kNumSystems> max_age_s = {7200, 1800, 14400, 7200};
  std::size_t per_satellite = 4;  // ephemerides kept per satellite
};

class EphemerisStore {
 public:
  explicit EphemerisStore(EphemerisStoreOptions options = {});

  // Adds or replaces (same issue of data and toe) an ephemeris.
  void add(const BroadcastEphemeris& e);

  // The ephemeris to use for (system, prn) at time t (never nullptr), or why there is none.
  OrRefusal<const BroadcastEphemeris*> select(GnssSystem system, int prn, GpsNanos t) const;

  // Satellites with at least one ephemeris, per system.
  std::array<int, kNumSystems> satelliteCounts() const;
  std::size_t size() const;  // ephemerides held

 private:
  EphemerisStoreOptions options_;
  std::map<std::pair<int, int>, std::vector<BroadcastEphemeris>> by_satellite_;  // (system, prn)
};

}  // namespace canyon
