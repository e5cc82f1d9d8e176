#pragma once
// GPS LNAV (L1 C/A) subframe decoding, IS-GPS-200 20.3.2-20.3.3: parity of every word, the
// ephemeris from subframes 1-3 once their issues of data agree (IODE of 2 and 3 = 8 LSBs of
// IODC of 1), and the Klobuchar coefficients of subframe 4 page 18.
//
// Words arrive as u-blox RXM-SFRBX delivers them: 30 bits right-aligned, data bits 29..6 and
// parity bits 5..0 (the receiver fills bits 31..30 with flags of its own; they are ignored). The receiver has already removed the D30* inversion of the data bits and
// applies it to the parity bits as well, so a word checks when the parity computed from its data
// and the previous word's D29*, D30* equals its parity bits, inverted when D30* is 1. (On the
// walk_0827 recording every word of all 80 subframes checks this way.)
#include <array>
#include <cstdint>
#include <map>
#include <optional>

#include "solver/gnss/ephemeris_bits.h"
#include "solver/gnss/gnss_ephemeris.h"

namespace canyon {

// Why the 10 words fail the LNAV checks (preamble, parity of a word), or nullopt.
std::optional<std::string> gpsLnavProblem(const std::array<std::uint32_t, 10>& words);

class GpsLnavDecoder {
 public:
  // One subframe of satellite `prn`. `reference` is a GPS time within a few days of the
  // transmission (the receiver's epoch time): the broadcast times of week are resolved against it.
  NavMessageResult add(int prn, const std::array<std::uint32_t, 10>& words, GpsNanos reference);

 private:
  struct Satellite {
    std::optional<NavBits> subframe[3];  // data bits (24 per word) of subframes 1, 2, 3
    std::optional<BroadcastEphemeris> last;  // last ephemeris returned
  };
  std::map<int, Satellite> satellites_;
};

}  // namespace canyon
