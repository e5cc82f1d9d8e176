#include "clients/adapters/rinex_signals.h"

#include <fmt/format.h>

#include <array>
#include <optional>

#include "solver/gnss/frequencies.h"
#include "solver/gnss/system.h"

namespace canyon {
namespace {

struct CodeChoice {
  const char* code;
  double frequency_hz;
  GroupDelayTerm group_delay;
};

const std::vector<CodeChoice>& preference(GnssSystem system) {
  static const std::array<std::vector<CodeChoice>, kNumSystems> kPreference = {{
      {{"C1C", kFrequencyL1, GroupDelayTerm::First}},
      {},
      {{"C1C", kFrequencyL1, GroupDelayTerm::First},
       {"C1X", kFrequencyL1, GroupDelayTerm::First},
       {"C1B", kFrequencyL1, GroupDelayTerm::First}},
      {{"C2I", kFrequencyB1I, GroupDelayTerm::First},
       {"C1I", kFrequencyB1I, GroupDelayTerm::First},
       {"C6I", kFrequencyB3I, GroupDelayTerm::None}},
  }};
  return kPreference[index(system)];
}

std::optional<double> companion(const RinexSatelliteValues& sat, char kind, const std::string& code) {
  const auto it = sat.values.find(std::string(1, kind) + code.substr(1));
  if (it == sat.values.end()) return std::nullopt;
  return it->second;
}

}  // namespace

std::vector<TrackedSignal> chooseRinexSignals(const RinexEpoch& epoch, std::map<std::string, int>* skipped) {
  std::vector<TrackedSignal> out;
  for (const RinexSatelliteValues& sat : epoch.satellites) {
    const auto system = systemFromLetter(sat.system);
    if (!system) {
      ++(*skipped)[fmt::format("{}: constellation not estimated", sat.system)];
      continue;
    }
    if (*system == GnssSystem::GLONASS) {
      ++(*skipped)["GLONASS: no orbit model (not used, as in the UBX path)"];
      continue;
    }
    if (sat.prn > 63) {
      ++(*skipped)[fmt::format("{}: PRN outside 1..63", systemName(*system))];
      continue;
    }
    const CodeChoice* chosen = nullptr;
    double pseudorange = 0;
    for (const CodeChoice& c : preference(*system)) {
      const auto it = sat.values.find(c.code);
      if (it != sat.values.end() && it->second > 0) {
        chosen = &c;
        pseudorange = it->second;
        break;
      }
    }
    if (!chosen) {
      ++(*skipped)[fmt::format("{}: no pseudorange on a signal canyon uses", systemName(*system))];
      continue;
    }
    TrackedSignal s;
    s.system = *system;
    s.prn = sat.prn;
    s.pseudorange_m = pseudorange;
    s.cn0_dbhz = companion(sat, 'S', chosen->code).value_or(0.0);
    s.doppler_hz = companion(sat, 'D', chosen->code).value_or(0.0);
    s.frequency_hz = chosen->frequency_hz;
    s.group_delay = chosen->group_delay;
    out.push_back(s);
  }
  return out;
}

}  // namespace canyon
