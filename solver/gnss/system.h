#pragma once
// GNSS constellations canyon estimates one receiver clock bias for.
#include <array>
#include <optional>
#include <string_view>

namespace canyon {

enum class GnssSystem : int { GPS = 0, GLONASS = 1, Galileo = 2, BeiDou = 3 };
constexpr int kNumSystems = 4;
constexpr std::array<GnssSystem, kNumSystems> kAllSystems = {GnssSystem::GPS, GnssSystem::GLONASS,
                                                             GnssSystem::Galileo, GnssSystem::BeiDou};

inline int index(GnssSystem s) { return static_cast<int>(s); }

// RINEX letters: G, R, E, C.
inline char systemLetter(GnssSystem s) {
  static constexpr char kLetters[kNumSystems] = {'G', 'R', 'E', 'C'};
  return kLetters[index(s)];
}
inline std::optional<GnssSystem> systemFromLetter(char c) {
  switch (c) {
    case 'G': return GnssSystem::GPS;
    case 'R': return GnssSystem::GLONASS;
    case 'E': return GnssSystem::Galileo;
    case 'C': return GnssSystem::BeiDou;
    default: return std::nullopt;
  }
}
inline std::string_view systemName(GnssSystem s) {
  static constexpr std::string_view kNames[kNumSystems] = {"GPS", "GLONASS", "Galileo", "BeiDou"};
  return kNames[index(s)];
}

}  // namespace canyon
