// Fuzz target: the u-blox adapter (framing, NAV-PVT, RXM-RAWX, RXM-SFRBX ephemerides, the
// pseudorange builder) on any byte stream, fed in chunks whose sizes the input chooses, so frames
// split across reads are exercised as a serial port delivers them.
#include <cstdint>

#include "clients/adapters/ubx_record_decoder.h"
#include "fuzz_bytes.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  canyon::fuzz::FuzzBytes in(data, size);
  const std::size_t chunk = 1 + in.byte() % 64;
  canyon::UbxRecordDecoder decoder("fuzz");
  while (in.remaining() > 0) {
    const std::size_t n = std::min(chunk, in.remaining());
    decoder.feed(in.here(), n);
    in.skip(n);
  }
  decoder.finish();
  decoder.summary();
  return 0;
}
