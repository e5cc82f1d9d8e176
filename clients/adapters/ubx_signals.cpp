#include "clients/adapters/ubx_signals.h"

#include <fmt/format.h>

namespace canyon {
namespace {

struct SignalEntry {
  std::uint8_t gnss_id;
  std::uint8_t sig_id;
  const char* name;
  double frequency;  // Hz; 0 for GLONASS FDMA (computed from freq_id)
};

constexpr double kL2 = 1227.60e6, kL5 = 1176.45e6, kE5b = 1207.14e6, kE6 = 1278.75e6;

constexpr SignalEntry kSignals[] = {
    {0, 0, "L1C/A", kFrequencyL1}, {0, 3, "L2 CL", kL2},       {0, 4, "L2 CM", kL2},
    {0, 6, "L5 I", kL5},           {0, 7, "L5 Q", kL5},
    {1, 0, "L1C/A", kFrequencyL1},
    {2, 0, "E1 C", kFrequencyL1},  {2, 1, "E1 B", kFrequencyL1}, {2, 3, "E5 aI", kL5},
    {2, 4, "E5 aQ", kL5},          {2, 5, "E5 bI", kE5b},        {2, 6, "E5 bQ", kE5b},
    {2, 8, "E6 B", kE6},           {2, 9, "E6 C", kE6},          {2, 10, "E6 A", kE6},
    {3, 0, "B1I D1", kFrequencyB1I}, {3, 1, "B1I D2", kFrequencyB1I}, {3, 2, "B2I D1", kE5b},
    {3, 3, "B2I D2", kE5b},        {3, 4, "B3I D1", kFrequencyB3I},        {3, 5, "B1 Cp", kFrequencyL1},
    {3, 6, "B1 Cd", kFrequencyL1}, {3, 7, "B2 ap", kL5},         {3, 8, "B2 ad", kL5},
    {3, 10, "B3I D2", kFrequencyB3I},
    {5, 0, "L1C/A", kFrequencyL1}, {5, 1, "L1S", kFrequencyL1},  {5, 4, "L2 CM", kL2},
    {5, 5, "L2 CL", kL2},          {5, 8, "L5 I", kL5},          {5, 9, "L5 Q", kL5},
    {6, 0, "L1 OF", 0},            {6, 2, "L2 OF", 0},
    {7, 0, "L5 A", kL5},
};

const SignalEntry* find(std::uint8_t gnss_id, std::uint8_t sig_id) {
  for (const SignalEntry& s : kSignals) {
    if (s.gnss_id == gnss_id && s.sig_id == sig_id) return &s;
  }
  return nullptr;
}

}  // namespace

std::optional<GnssSystem> systemFromUbxGnssId(std::uint8_t gnss_id) {
  switch (gnss_id) {
    case 0: return GnssSystem::GPS;
    case 2: return GnssSystem::Galileo;
    case 3: return GnssSystem::BeiDou;
    case 6: return GnssSystem::GLONASS;
    default: return std::nullopt;
  }
}

std::string ubxGnssName(std::uint8_t gnss_id) {
  static const char* const kNames[] = {"GPS", "SBAS", "Galileo", "BeiDou", "IMES", "QZSS", "GLONASS", "NavIC"};
  if (gnss_id < 8) return kNames[gnss_id];
  return fmt::format("gnssId {}", gnss_id);
}

std::string ubxSignalName(std::uint8_t gnss_id, std::uint8_t sig_id) {
  const SignalEntry* s = find(gnss_id, sig_id);
  if (!s) return fmt::format("{} sigId {}", ubxGnssName(gnss_id), sig_id);
  return fmt::format("{} {}", ubxGnssName(gnss_id), s->name);
}

std::optional<double> ubxSignalFrequency(std::uint8_t gnss_id, std::uint8_t sig_id, std::uint8_t freq_id) {
  const SignalEntry* s = find(gnss_id, sig_id);
  if (!s) return std::nullopt;
  if (gnss_id == 6) {
    if (freq_id > 13) return std::nullopt;
    const int k = static_cast<int>(freq_id) - 7;
    return sig_id == 0 ? 1602.0e6 + k * 0.5625e6 : 1246.0e6 + k * 0.4375e6;
  }
  return s->frequency;
}

}  // namespace canyon
