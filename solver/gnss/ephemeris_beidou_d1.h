#pragma once
// BeiDou D1 navigation message decoding (BDS-SIS-ICD-B1I 3.0 section 5.2, the same message on
// B1I and B3I of the MEO and IGSO satellites): the BCH(15,11) check of every codeword, the
// ephemeris from subframes 1-3 of one frame (seconds of week 0, 6, 12 s apart), and the BeiDou
// Klobuchar coefficients of subframe 1.
//
// Words arrive as u-blox RXM-SFRBX delivers them: 30 bits right-aligned and already
// de-interleaved. Word 1: 15 plain bits (preamble, revision), then one codeword of 11 data bits
// (bits 14..4) and 4 parity bits. Words 2-10: 22 data bits (29..8), then the 4 parity bits of the
// first 11 data bits and the 4 of the second. The D1 clock parameters refer to B3I; B1I users
// subtract TGD1 and B2I users TGD2. The geostationary satellites broadcast D2, which is not
// decoded here.
#include <array>
#include <cstdint>
#include <map>
#include <optional>

#include "solver/gnss/ephemeris_bits.h"
#include "solver/gnss/gnss_ephemeris.h"

namespace canyon {

// The 4 parity bits of a BCH(15,11) codeword with generator x^4 + x + 1.
std::uint32_t beidouBchParity(std::uint32_t data11);

// Why the 10 words fail the D1 checks (preamble, a codeword's parity), or nullopt.
std::optional<std::string> beidouD1Problem(const std::array<std::uint32_t, 10>& words);

class BeidouD1Decoder {
 public:
  // One subframe of satellite `prn`; `reference` as for GpsLnavDecoder::add.
  NavMessageResult add(int prn, const std::array<std::uint32_t, 10>& words, GpsNanos reference);

 private:
  struct Subframe {
    NavBits bits;       // the 224 data bits
    std::uint32_t sow;  // BDT seconds of week at its start
  };
  struct Satellite {
    std::optional<Subframe> subframe[3];
    std::optional<BroadcastEphemeris> last;
  };
  std::map<int, Satellite> satellites_;
};

}  // namespace canyon
