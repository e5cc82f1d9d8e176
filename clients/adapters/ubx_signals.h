#pragma once
// u-blox GNSS and signal identifiers (gnssId, sigId of RXM-RAWX and RXM-SFRBX, as in the u-blox
// F9/X20 interface descriptions) mapped to canyon's constellations, readable names and carrier
// frequencies.
#include <cstdint>
#include <optional>
#include <string>

#include "solver/gnss/frequencies.h"
#include "solver/gnss/system.h"

namespace canyon {

// gnssId 0 GPS, 2 Galileo, 3 BeiDou, 6 GLONASS. SBAS (1), IMES (4), QZSS (5) and NavIC (7) are
// constellations canyon does not estimate a clock for: nullopt.
std::optional<GnssSystem> systemFromUbxGnssId(std::uint8_t gnss_id);

// "GPS", "SBAS", "Galileo", "BeiDou", "IMES", "QZSS", "GLONASS", "NavIC" or "gnssId 9".
std::string ubxGnssName(std::uint8_t gnss_id);

// "GPS L1C/A", "Galileo E1 C", "BeiDou B3I D1", ... or "GPS sigId 12" for an unknown one.
std::string ubxSignalName(std::uint8_t gnss_id, std::uint8_t sig_id);

// Carrier frequency in Hz; GLONASS FDMA signals use freq_id (0..13, channel k = freq_id - 7).
// nullopt for an unknown signal.
std::optional<double> ubxSignalFrequency(std::uint8_t gnss_id, std::uint8_t sig_id, std::uint8_t freq_id = 7);

}  // namespace canyon
