#include "clients/adapters/ubx_rawx.h"

#include <fmt/format.h>

#include <cmath>

#include "clients/adapters/ubx_payload.h"
#include "solver/gnss/gnss_ephemeris_time.h"

namespace canyon {
namespace {

constexpr std::size_t kHeader = 16;
constexpr std::size_t kBlock = 32;

OrRefusal<RawxEpoch> fail(std::string reason) { return Refusal{RefusalCode::InvalidValue, std::move(reason)}; }

}  // namespace

GpsNanos RawxEpoch::time() const { return gpsTimeFromWeekTow(week, receiver_tow_s); }

OrRefusal<RawxEpoch> parseRawx(const std::vector<std::uint8_t>& payload) {
  if (payload.size() < kHeader) {
    return fail(fmt::format("RXM-RAWX payload has {} bytes, fewer than its 16-byte header", payload.size()));
  }
  const UbxPayloadReader r(payload);
  const std::size_t count = r.u1(11);
  if (payload.size() != kHeader + kBlock * count) {
    return fail(fmt::format("RXM-RAWX payload has {} bytes, numMeas {} needs 16 + 32 x {} = {}", payload.size(),
                                 count, count, kHeader + kBlock * count));
  }
  RawxEpoch e;
  e.receiver_tow_s = r.r8(0);
  e.week = r.u2(8);
  e.leap_seconds = r.i1(10);
  const std::uint8_t status = r.u1(12);
  e.leap_seconds_valid = status & 0x01;
  e.clock_reset = status & 0x02;
  e.version = r.u1(13);
  if (e.week > 9999) return fail(fmt::format("RXM-RAWX week {} is implausible (more than 9999)", e.week));
  if (!std::isfinite(e.receiver_tow_s) || e.receiver_tow_s < 0 || e.receiver_tow_s >= 604800.0) {
    return fail(fmt::format("RXM-RAWX rcvTow {} is outside [0, 604800) s", e.receiver_tow_s));
  }
  e.measurements.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t o = kHeader + kBlock * i;
    RawxMeasurement m;
    m.pseudorange_m = r.r8(o);
    m.carrier_phase_cycles = r.r8(o + 8);
    m.doppler_hz = r.r4(o + 16);
    m.gnss_id = r.u1(o + 20);
    m.sv_id = r.u1(o + 21);
    m.sig_id = r.u1(o + 22);
    m.freq_id = r.u1(o + 23);
    m.lock_time_ms = r.u2(o + 24);
    m.cn0_dbhz = r.u1(o + 26);
    m.pseudorange_sigma_m = 0.01 * std::ldexp(1.0, r.u1(o + 27) & 0x0F);
    m.tracking_status = r.u1(o + 30);
    if (!std::isfinite(m.pseudorange_m) || !std::isfinite(m.doppler_hz)) {
      return fail(fmt::format("RXM-RAWX measurement {} has a non-finite pseudorange or Doppler", i + 1));
    }
    e.measurements.push_back(m);
  }
  return e;
}

}  // namespace canyon
