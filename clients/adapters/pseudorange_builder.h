#pragma once
// Turns one epoch of tracked signals (from RXM-RAWX or a RINEX observation file) into canyon's
// PseudorangeEpoch: one signal per satellite, the
// satellite's position, velocity and clock at the transmission time from the broadcast
// ephemeris, and the ionospheric, tropospheric, elevation and azimuth terms seen from a receiver
// position estimate, so that pr + satellite_clock - iono - tropo is the corrected pseudorange of
// the pseudorange model (solver/gnss/pseudorange_model.h).
//
// Signal choice (by u-blox sigId, first tracked one in the preference list of its system):
//   GPS      L1C/A (0)                        clock from LNAV, minus TGD
//   Galileo  E1 C (0), then E1 B (1)          clock from I/NAV (E1/E5b), minus BGD(E1,E5b)
//   BeiDou   B1I D1 (0), B1I D2 (1), B3I D1 (4), B3I D2 (10)
//            B1I minus TGD1; B3I is the D1 clock's reference signal (no group delay). B1C (5) is
//            not chosen: its group delay comes with B-CNAV1, which is not decoded.
//   GLONASS  none: there is no GLONASS ephemeris decoder.
// Other formats choose their signals themselves (rinex_signals.h) and pass TrackedSignals.
// Transmission time: t_tx = t_rx - pr / c - dt_sv(t_tx) (two passes). The receiver position
// for elevation, azimuth and the atmosphere is the caller's estimate when given, else the
// builder's own single point solution of this epoch's pseudoranges without atmospheric terms
// (which is within tens of metres: plenty for look angles and the models), else the last one.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "clients/adapters/ubx_rawx.h"
#include "solver/gnss/ephemeris_store.h"
#include "solver/gnss/klobuchar.h"
#include "solver/gnss/saastamoinen.h"
#include "solver/measurements.h"

namespace canyon {

struct PseudorangeBuilderOptions {
  // u-blox sigIds in order of preference, per system (GPS, GLONASS, Galileo, BeiDou).
  std::array<std::vector<int>, kNumSystems> signal_preference = {
      std::vector<int>{0}, std::vector<int>{}, std::vector<int>{0, 1}, std::vector<int>{0, 1, 4, 10}};
  double elevation_mask = 0;       // rad; satellites below are left out (0: only those below the horizon)
  double min_cn0_dbhz = 0;         // weaker signals are left out
  bool apply_ionosphere = true;    // Klobuchar (GPS coefficients, else BeiDou's)
  bool apply_troposphere = true;   // Saastamoinen
  SaastamoinenOptions troposphere;
  // How long the last own position estimate may stand in when an epoch cannot give one, s.
  double max_position_age_s = 60.0;
};

// Which broadcast group delay the user of a signal subtracts from the satellite clock
// (BroadcastEphemeris::group_delay_1 / _2), or none when the signal is the clock's reference.
enum class GroupDelayTerm { None, First, Second };

// One satellite's chosen signal, in whatever format it arrived.
struct TrackedSignal {
  GnssSystem system = GnssSystem::GPS;
  int prn = 0;
  double pseudorange_m = 0;
  double cn0_dbhz = 0;
  double doppler_hz = 0;
  double frequency_hz = 0;  // carrier, for the ionosphere's 1/f^2 (0: unknown)
  GroupDelayTerm group_delay = GroupDelayTerm::None;
};

// What the builder did with the signals of the epochs it was given.
struct PseudorangeBuildSummary {
  int epochs = 0;
  int epochs_without_position = 0;  // epochs whose corrections could not be computed
  int epochs_without_ionosphere = 0;  // no Klobuchar coefficients yet
  std::array<int, kNumSystems> observations{};  // satellites written, per system
  std::map<std::string, int> skipped;           // reason -> signals or satellites left out
};

class PseudorangeBuilder {
 public:
  explicit PseudorangeBuilder(PseudorangeBuilderOptions options = {});

  // The epoch (observations in RAWX order). receiver_position: an external estimate (ECEF) to
  // use for look angles and corrections; nullopt lets the builder find its own.
  PseudorangeEpoch build(const RawxEpoch& rawx, const EphemerisStore& ephemerides,
                         const IonosphereCoefficients& ionosphere,
                         const std::optional<Vec3>& receiver_position = std::nullopt);
  // The same for signals already chosen (one per satellite) at receiver time t_rx.
  PseudorangeEpoch build(GpsNanos t_rx, const std::vector<TrackedSignal>& signals, const EphemerisStore& ephemerides,
                         const IonosphereCoefficients& ionosphere,
                         const std::optional<Vec3>& receiver_position = std::nullopt);

  // Counts one signal or satellite left out by the caller's own choice, under `reason`.
  void skip(const std::string& reason) { ++summary_.skipped[reason]; }

  const PseudorangeBuildSummary& summary() const { return summary_; }
  const PseudorangeBuilderOptions& options() const { return options_; }

 private:
  struct Candidate {
    SatelliteObservation obs;
    double frequency_hz = 0;
  };
  std::vector<TrackedSignal> chooseRawxSignals(const RawxEpoch& rawx);
  std::optional<Candidate> candidateFor(const TrackedSignal& s, GpsNanos t_rx, const EphemerisStore& ephemerides);
  std::optional<Vec3> ownPosition(const std::vector<Candidate>& candidates, GpsNanos t);

  PseudorangeBuilderOptions options_;
  PseudorangeBuildSummary summary_;
  std::optional<std::pair<GpsNanos, Vec3>> last_position_;
};

}  // namespace canyon
