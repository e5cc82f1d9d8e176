#pragma once
// UBX-RXM-SFRBX (class 0x02, id 0x13): one broadcast navigation subframe or page as the receiver
// decoded it. Payload: gnssId, svId, sigId (reserved before protocol 27), freqId, numWords,
// chn, version, reserved, then numWords little-endian 32-bit words.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "solver/or_refusal.h"

namespace canyon {

constexpr std::uint8_t kUbxIdSfrbx = 0x13;

struct SfrbxMessage {
  std::uint8_t gnss_id = 0, sv_id = 0, sig_id = 0, freq_id = 0;
  std::uint8_t channel = 0, version = 0;
  std::vector<std::uint32_t> words;
};

// Refused when the length disagrees with numWords.
OrRefusal<SfrbxMessage> parseSfrbx(const std::vector<std::uint8_t>& payload);

}  // namespace canyon
