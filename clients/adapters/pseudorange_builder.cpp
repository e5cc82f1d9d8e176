#include "clients/adapters/pseudorange_builder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "clients/adapters/ubx_signals.h"
#include "solver/geodesy.h"
#include "solver/gnss/ephemeris_orbit.h"
#include "solver/gnss/spp.h"

namespace canyon {
namespace {

// Group delay the signal's user subtracts from the broadcast clock, s.
double groupDelay(const BroadcastEphemeris& e, GroupDelayTerm term) {
  switch (term) {
    case GroupDelayTerm::First: return e.group_delay_1;
    case GroupDelayTerm::Second: return e.group_delay_2;
    case GroupDelayTerm::None: return 0.0;
  }
  return 0.0;
}

// The group delay term of a u-blox signal: GPS L1 C/A TGD, Galileo E1 BGD(E1,E5b), BeiDou B1I
// TGD1 and B2I TGD2; B3I is the D1 clock's reference.
GroupDelayTerm ubxGroupDelayTerm(GnssSystem system, std::uint8_t sig_id) {
  switch (system) {
    case GnssSystem::GPS:
    case GnssSystem::Galileo: return GroupDelayTerm::First;
    case GnssSystem::BeiDou:
      if (sig_id == 0 || sig_id == 1) return GroupDelayTerm::First;
      if (sig_id == 2 || sig_id == 3) return GroupDelayTerm::Second;
      return GroupDelayTerm::None;
    case GnssSystem::GLONASS: return GroupDelayTerm::None;
  }
  return GroupDelayTerm::None;
}

constexpr double kMaxPseudorangeM = 1e9;

int preferenceRank(const std::vector<int>& preference, std::uint8_t sig_id) {
  const auto it = std::find(preference.begin(), preference.end(), static_cast<int>(sig_id));
  return it == preference.end() ? -1 : static_cast<int>(it - preference.begin());
}

}  // namespace

PseudorangeBuilder::PseudorangeBuilder(PseudorangeBuilderOptions options) : options_(std::move(options)) {}

std::optional<PseudorangeBuilder::Candidate> PseudorangeBuilder::candidateFor(const TrackedSignal& s, GpsNanos t_rx,
                                                                              const EphemerisStore& ephemerides) {
  const auto selected = ephemerides.select(s.system, s.prn, t_rx);
  if (!selected) {
    ++summary_.skipped[fmt::format("{}: {}", systemName(s.system), selected.refusal().reason)];
    return std::nullopt;
  }
  const BroadcastEphemeris* eph = *selected;
  Candidate c;
  c.frequency_hz = s.frequency_hz;
  SatelliteObservation& obs = c.obs;
  obs.system = s.system;
  obs.prn = s.prn;
  obs.pseudorange = s.pseudorange_m;
  obs.cn0 = s.cn0_dbhz;
  obs.doppler = s.doppler_hz;
  // The receiver clock offset is in both t_rx and the pseudorange, so t_rx - pr / c is the
  // transmission time in system time up to the satellite clock offset.
  const GpsNanos t_signal = t_rx - fromSeconds(s.pseudorange_m / kSpeedOfLight);
  SatelliteState state = satelliteState(*eph, t_signal);
  for (int pass = 0; pass < 2; ++pass) state = satelliteState(*eph, t_signal - fromSeconds(state.clock_bias));
  obs.sat_position = state.position;
  obs.sat_velocity = state.velocity;
  obs.satellite_clock = (state.clock_bias - groupDelay(*eph, s.group_delay)) * kSpeedOfLight;
  return c;
}

std::optional<Vec3> PseudorangeBuilder::ownPosition(const std::vector<Candidate>& candidates, GpsNanos t) {
  PseudorangeEpoch epoch;
  epoch.time = t;
  for (const auto& c : candidates) epoch.observations.push_back(c.obs);
  SppOptions spp;
  spp.weighting.enabled = false;  // no elevations yet
  if (last_position_ && std::abs(secondsBetween(last_position_->first, t)) <= options_.max_position_age_s) {
    spp.initial_position = last_position_->second;
  }
  if (const auto solution = solveSpp(epoch, spp)) {
    last_position_ = {{t, solution->position}};
    return solution->position;
  }
  if (last_position_ && std::abs(secondsBetween(last_position_->first, t)) <= options_.max_position_age_s) {
    return last_position_->second;
  }
  return std::nullopt;
}

std::vector<TrackedSignal> PseudorangeBuilder::chooseRawxSignals(const RawxEpoch& rawx) {
  // One signal per satellite: the best-ranked tracked signal of the preference list.
  std::map<std::pair<int, int>, const RawxMeasurement*> chosen;  // (system, prn) -> measurement
  for (const RawxMeasurement& m : rawx.measurements) {
    const auto system = systemFromUbxGnssId(m.gnss_id);
    if (!system) {
      ++summary_.skipped[fmt::format("{}: constellation not estimated", ubxGnssName(m.gnss_id))];
      continue;
    }
    const auto& preference = options_.signal_preference[index(*system)];
    const int rank = preferenceRank(preference, m.sig_id);
    if (rank < 0) {
      ++summary_.skipped[fmt::format("{}: signal not used (one signal per satellite)", ubxSignalName(m.gnss_id, m.sig_id))];
      continue;
    }
    if (!m.pseudorangeValid() || !(m.pseudorange_m > 0)) {
      ++summary_.skipped[fmt::format("{}: pseudorange not valid (trkStat)", ubxSignalName(m.gnss_id, m.sig_id))];
      continue;
    }
    if (m.sv_id < 1 || m.sv_id > 63) {
      ++summary_.skipped[fmt::format("{}: svId outside 1..63", ubxGnssName(m.gnss_id))];
      continue;
    }
    const std::pair<int, int> key{index(*system), m.sv_id};
    auto [it, inserted] = chosen.emplace(key, &m);
    if (!inserted) {
      const int held = preferenceRank(preference, it->second->sig_id);
      if (rank < held) it->second = &m;
      ++summary_.skipped[fmt::format("{}: other signal of a satellite already used", systemName(*system))];
    }
  }
  std::vector<const RawxMeasurement*> in_order;  // keep the RAWX order
  for (const RawxMeasurement& m : rawx.measurements) {
    const auto system = systemFromUbxGnssId(m.gnss_id);
    if (!system) continue;
    const auto it = chosen.find({index(*system), m.sv_id});
    if (it != chosen.end() && it->second == &m) in_order.push_back(&m);
  }

  std::vector<TrackedSignal> signals;
  for (const RawxMeasurement* m : in_order) {
    TrackedSignal s;
    s.system = *systemFromUbxGnssId(m->gnss_id);
    s.prn = m->sv_id;
    s.pseudorange_m = m->pseudorange_m;
    s.cn0_dbhz = m->cn0_dbhz;
    s.doppler_hz = m->doppler_hz;
    s.frequency_hz = ubxSignalFrequency(m->gnss_id, m->sig_id, m->freq_id).value_or(0.0);
    s.group_delay = ubxGroupDelayTerm(s.system, m->sig_id);
    signals.push_back(s);
  }
  return signals;
}

PseudorangeEpoch PseudorangeBuilder::build(const RawxEpoch& rawx, const EphemerisStore& ephemerides,
                                           const IonosphereCoefficients& ionosphere,
                                           const std::optional<Vec3>& receiver_position) {
  return build(rawx.time(), chooseRawxSignals(rawx), ephemerides, ionosphere, receiver_position);
}

PseudorangeEpoch PseudorangeBuilder::build(GpsNanos t_rx, const std::vector<TrackedSignal>& signals,
                                           const EphemerisStore& ephemerides, const IonosphereCoefficients& ionosphere,
                                           const std::optional<Vec3>& receiver_position) {
  ++summary_.epochs;
  std::vector<Candidate> candidates;
  for (const TrackedSignal& signal : signals) {
    // GNSS pseudoranges are 2e7 to 4e7 m; far beyond, the value is garbage and would overflow
    // the transmission time.
    if (!(signal.pseudorange_m > 0 && signal.pseudorange_m < kMaxPseudorangeM)) {
      ++summary_.skipped["pseudorange outside (0, 1e9) m"];
      continue;
    }
    if (signal.cn0_dbhz < options_.min_cn0_dbhz) {
      ++summary_.skipped["C/N0 below the minimum"];
      continue;
    }
    if (auto c = candidateFor(signal, t_rx, ephemerides)) candidates.push_back(*c);
  }

  PseudorangeEpoch epoch;
  epoch.time = t_rx;
  const std::optional<Vec3> position = receiver_position ? receiver_position : ownPosition(candidates, t_rx);
  if (!position) {
    // No look angles and no corrections: the observations go out as they are (elevation 0).
    ++summary_.epochs_without_position;
    for (const auto& c : candidates) {
      epoch.observations.push_back(c.obs);
      ++summary_.observations[index(c.obs.system)];
    }
    return epoch;
  }
  const Geodetic receiver = ecefToGeodetic(*position);
  bool counted_missing_iono = false;
  for (auto& c : candidates) {
    SatelliteObservation& obs = c.obs;
    const LookAngles look = lookAngles(*position, obs.sat_position);
    if (look.elevation < options_.elevation_mask) {
      ++summary_.skipped["below the elevation mask"];
      continue;
    }
    obs.elevation = look.elevation;
    obs.azimuth = look.azimuth;
    if (options_.apply_troposphere) obs.tropo = saastamoinenDelay(receiver, look.elevation, options_.troposphere);
    if (options_.apply_ionosphere) {
      const auto iono = ionosphereDelay(ionosphere, receiver, look.elevation, look.azimuth, t_rx, c.frequency_hz);
      if (iono) {
        obs.iono = *iono;
      } else if (!counted_missing_iono) {
        ++summary_.epochs_without_ionosphere;
        counted_missing_iono = true;
      }
    }
    epoch.observations.push_back(obs);
    ++summary_.observations[index(obs.system)];
  }
  return epoch;
}

}  // namespace canyon
