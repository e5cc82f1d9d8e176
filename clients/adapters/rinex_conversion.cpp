#include "clients/adapters/rinex_conversion.h"

#include "clients/adapters/rinex_observation.h"
#include "clients/adapters/rinex_signals.h"
#include "solver/gnss/spp.h"

namespace canyon {

RinexConversion convertRinex(std::istream& observations, const std::string& observation_name,
                             const std::vector<RinexNavigation>& navigation, const RinexConversionOptions& options) {
  RinexConversion out;
  RinexConversionSummary& summary = out.summary;
  EphemerisStore store(options.ephemerides);
  IonosphereCoefficients ionosphere;
  for (const RinexNavigation& nav : navigation) {
    for (const BroadcastEphemeris& e : nav.ephemerides) {
      store.add(e);
      ++summary.ephemerides[index(e.system)];
    }
    if (nav.ionosphere.gps) ionosphere.gps = nav.ionosphere.gps;
    if (nav.ionosphere.beidou) ionosphere.beidou = nav.ionosphere.beidou;
    for (const auto& [reason, n] : nav.skipped) summary.skipped["navigation: " + reason] += n;
    summary.issues.insert(summary.issues.end(), nav.issues.begin(), nav.issues.end());
  }
  summary.ionosphere_source = ionosphere.gps ? "GPS" : ionosphere.beidou ? "BeiDou" : "none";

  PseudorangeBuilder builder(options.pseudoranges);
  RinexObservationReader reader(observations, observation_name);
  std::map<std::string, int> signal_skips;
  while (const auto epoch = reader.next()) {
    ++summary.epochs_read;
    PseudorangeEpoch built = builder.build(epoch->time, chooseRinexSignals(*epoch, &signal_skips), store, ionosphere);
    if (built.observations.empty()) {
      ++summary.skipped["epoch with no usable satellite (no ephemerides?)"];
      continue;
    }
    if (options.spp_fixes) {
      if (const auto s = solveSpp(built, SppOptions{})) {
        out.records.emplace_back(toPositionFix(*s));
        ++summary.fixes;
      } else {
        ++summary.skipped["epoch without an SPP fix"];
      }
    }
    out.records.emplace_back(std::move(built));
    ++summary.gnss_epochs;
  }
  for (const auto& [reason, n] : reader.skipped()) summary.skipped["observation: " + reason] += n;
  for (const auto& [reason, n] : signal_skips) summary.skipped["signal: " + reason] += n;
  for (const auto& [reason, n] : builder.summary().skipped) summary.skipped["signal: " + reason] += n;
  summary.issues.insert(summary.issues.end(), reader.issues().begin(), reader.issues().end());
  return out;
}

}  // namespace canyon
