#pragma once
// Galileo I/NAV (E1-B) page decoding, Galileo OS SIS ICD 4.3: the even/odd page pair that u-blox
// RXM-SFRBX delivers as 8 words (even page in words 1-4, odd page in words 5-8, bits MSB first),
// its CRC-24Q, and the ephemeris from words 1-4 with one IODnav plus the group delays and health
// of word 5. Alert pages and the other word types are accepted and ignored. Clock parameters of
// I/NAV refer to the E1/E5b combination: a single-frequency E1 user subtracts BGD(E1,E5b).
#include <array>
#include <cstdint>
#include <map>
#include <optional>

#include "solver/gnss/ephemeris_bits.h"
#include "solver/gnss/gnss_ephemeris.h"

namespace canyon {

// CRC-24Q (generator 0x1864CFB, as Galileo and RTCM 3 use) of the `count` bits from `start`.
std::uint32_t crc24q(const NavBits& bits, int start, int count);

class GalileoInavDecoder {
 public:
  // One page pair of satellite `prn`; `reference` as for GpsLnavDecoder::add.
  NavMessageResult add(int prn, const std::array<std::uint32_t, 8>& words, GpsNanos reference);

 private:
  struct Satellite {
    std::optional<NavBits> word[5];  // the 128-bit data words of types 1..5
    std::optional<BroadcastEphemeris> last;
  };
  std::map<int, Satellite> satellites_;
};

}  // namespace canyon
