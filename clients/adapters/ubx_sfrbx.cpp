#include "clients/adapters/ubx_sfrbx.h"

#include <fmt/format.h>

#include "clients/adapters/ubx_payload.h"

namespace canyon {

OrRefusal<SfrbxMessage> parseSfrbx(const std::vector<std::uint8_t>& payload) {
  auto fail = [](std::string reason) -> OrRefusal<SfrbxMessage> {
    return Refusal{RefusalCode::InvalidValue, std::move(reason)};
  };
  if (payload.size() < 8) return fail(fmt::format("RXM-SFRBX payload has {} bytes, fewer than its 8-byte header", payload.size()));
  const UbxPayloadReader r(payload);
  const std::size_t count = r.u1(4);
  if (payload.size() != 8 + 4 * count) {
    return fail(fmt::format("RXM-SFRBX payload has {} bytes, numWords {} needs 8 + 4 x {} = {}", payload.size(), count,
                            count, 8 + 4 * count));
  }
  SfrbxMessage m;
  m.gnss_id = r.u1(0);
  m.sv_id = r.u1(1);
  m.sig_id = r.u1(2);
  m.freq_id = r.u1(3);
  m.channel = r.u1(5);
  m.version = r.u1(6);
  m.words.reserve(count);
  for (std::size_t i = 0; i < count; ++i) m.words.push_back(r.u4(8 + 4 * i));
  return m;
}

}  // namespace canyon
