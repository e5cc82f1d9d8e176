#include "clients/adapters/ubx_record_decoder.h"

#include <fmt/format.h>

#include <algorithm>

#include "clients/adapters/ubx_rawx.h"
#include "clients/adapters/ubx_sfrbx.h"
#include "clients/adapters/ubx_signals.h"
#include "solver/gnss/spp.h"

namespace canyon {
namespace {

std::string messageName(std::uint8_t cls, std::uint8_t id) {
  if (cls == kUbxClassRxm && id == kUbxIdRawx) return "RXM-RAWX";
  if (cls == kUbxClassRxm && id == kUbxIdSfrbx) return "RXM-SFRBX";
  if (cls == kUbxClassNav && id == kUbxIdNavPvt) return "NAV-PVT";
  if (cls == kUbxClassNav && id == kUbxIdNavDop) return "NAV-DOP";
  return fmt::format("0x{:02x} 0x{:02x}", cls, id);
}

template <std::size_t N>
std::optional<std::array<std::uint32_t, N>> firstWords(const SfrbxMessage& m) {
  if (m.words.size() < N) return std::nullopt;
  std::array<std::uint32_t, N> out{};
  std::copy(m.words.begin(), m.words.begin() + N, out.begin());
  return out;
}

}  // namespace

UbxRecordDecoder::UbxRecordDecoder(std::string source_name, UbxRecordDecoderOptions options)
    : source_(std::move(source_name)),
      options_(std::move(options)),
      frames_(options_.frames),
      store_(options_.ephemerides),
      ionosphere_(options_.initial_ionosphere),
      builder_(options_.pseudoranges) {
  if (ionosphere_.gps) gps_coefficients_origin_ = "given";
  if (ionosphere_.beidou) beidou_coefficients_origin_ = "given";
}

std::vector<LogRecord> UbxRecordDecoder::feed(const std::uint8_t* data, std::size_t size) {
  std::vector<LogRecord> out;
  frames_.feed(data, size);
  drain(out);
  return out;
}

std::vector<LogRecord> UbxRecordDecoder::finish() {
  std::vector<LogRecord> out;
  frames_.finish();
  drain(out);
  return out;
}

void UbxRecordDecoder::drain(std::vector<LogRecord>& out) {
  while (true) {
    const auto frame = frames_.next();
    for (const UbxFrameProblem& p : frames_.takeProblems()) problem(p.offset, p.reason);
    if (!frame) break;
    handle(*frame, out);
  }
}

void UbxRecordDecoder::problem(std::uint64_t offset, const std::string& reason) {
  ++summary_.problem_count;
  if (summary_.problems.size() < options_.max_problem_messages) {
    summary_.problems.push_back(fmt::format("{}:offset {}: {}", source_, offset, reason));
  }
}

std::optional<GpsNanos> UbxRecordDecoder::referenceTime() const {
  if (last_epoch_time_) return last_epoch_time_;
  return utc_reference_;
}

void UbxRecordDecoder::handle(const UbxFrame& frame, std::vector<LogRecord>& out) {
  ++summary_.messages[messageName(frame.msg_class, frame.msg_id)];
  try {
    if (frame.msg_class == kUbxClassRxm && frame.msg_id == kUbxIdRawx) handleRawx(frame, out);
    else if (frame.msg_class == kUbxClassRxm && frame.msg_id == kUbxIdSfrbx) handleSfrbx(frame);
    else if (frame.msg_class == kUbxClassNav && frame.msg_id == kUbxIdNavPvt) handleNavPvt(frame, out);
    else if (frame.msg_class == kUbxClassNav && frame.msg_id == kUbxIdNavDop) handleNavDop(frame);
  } catch (const std::exception& e) {
    // The parsers check lengths first; this is the backstop that keeps one message from ending
    // the stream.
    problem(frame.offset, fmt::format("{}: {}", messageName(frame.msg_class, frame.msg_id), e.what()));
    skip("message that could not be decoded");
  }
}

void UbxRecordDecoder::handleRawx(const UbxFrame& frame, std::vector<LogRecord>& out) {
  const auto rawx = parseRawx(frame.payload);
  if (!rawx) {
    problem(frame.offset, rawx.refusal().reason);
    skip("RXM-RAWX malformed");
    return;
  }
  const GpsNanos t = rawx->time();
  if (last_epoch_time_ && t <= *last_epoch_time_) {
    problem(frame.offset, fmt::format("RXM-RAWX time {} s is not after the previous epoch's {} s", toSeconds(t),
                                      toSeconds(*last_epoch_time_)));
    skip("RXM-RAWX not after the previous epoch");
    return;
  }
  last_epoch_time_ = t;
  // The builder prefers the GPS coefficients (klobuchar.h): record which set served this epoch.
  summary_.ionosphere_source = ionosphere_.gps      ? gps_coefficients_origin_
                               : ionosphere_.beidou ? beidou_coefficients_origin_
                                                    : "none";
  PseudorangeEpoch epoch = builder_.build(*rawx, store_, ionosphere_);
  if (epoch.observations.empty()) {
    skip("RXM-RAWX with no usable satellite (no ephemerides yet?)");
    return;
  }
  if (options_.fix_source == FixSource::Spp) {
    if (const auto s = solveSpp(epoch, SppOptions{})) {
      out.emplace_back(toPositionFix(*s));
      ++summary_.fixes;
      last_fix_time_ = s->time;
    } else {
      skip("epoch without an SPP fix");
    }
  }
  out.emplace_back(std::move(epoch));
  ++summary_.gnss_epochs;
}

void UbxRecordDecoder::handleSfrbx(const UbxFrame& frame) {
  const auto m = parseSfrbx(frame.payload);
  if (!m) {
    problem(frame.offset, m.refusal().reason);
    skip("RXM-SFRBX malformed");
    return;
  }
  const auto reference = referenceTime();
  if (!reference) {
    skip("RXM-SFRBX before the receiver's time was known");
    return;
  }
  const auto system = systemFromUbxGnssId(m->gnss_id);
  NavMessageResult r;
  if (system == GnssSystem::GPS && m->sig_id == 0 && m->words.size() == 10) {
    r = gps_.add(m->sv_id, *firstWords<10>(*m), *reference);
  } else if (system == GnssSystem::Galileo && m->sig_id == 1 && m->words.size() == 8) {
    r = galileo_.add(m->sv_id, *firstWords<8>(*m), *reference);
  } else if (system == GnssSystem::BeiDou && (m->sig_id == 0 || m->sig_id == 4) && m->words.size() == 10) {
    r = beidou_.add(m->sv_id, *firstWords<10>(*m), *reference);
  } else {
    skip(fmt::format("RXM-SFRBX {} navigation data not decoded", ubxSignalName(m->gnss_id, m->sig_id)));
    return;
  }
  useNavResult(r, *system, m->sv_id, frame);
}

void UbxRecordDecoder::useNavResult(const NavMessageResult& r, GnssSystem system, int prn, const UbxFrame& frame) {
  if (r.rejected) {
    problem(frame.offset, fmt::format("RXM-SFRBX {}{:02d}: {}", systemLetter(system), prn, *r.rejected));
    skip(fmt::format("RXM-SFRBX {} rejected", systemName(system)));
    return;
  }
  if (r.ephemeris) {
    store_.add(*r.ephemeris);
    ++summary_.ephemerides[index(system)];
  }
  if (r.klobuchar) {
    if (system == GnssSystem::GPS) {
      ionosphere_.gps = r.klobuchar;
      gps_coefficients_origin_ = "GPS";
    }
    if (system == GnssSystem::BeiDou) {
      ionosphere_.beidou = r.klobuchar;
      beidou_coefficients_origin_ = "BeiDou";
    }
  }
}

void UbxRecordDecoder::handleNavDop(const UbxFrame& frame) {
  const auto dop = parseNavDop(frame.payload);
  if (!dop) {
    problem(frame.offset, dop.refusal().reason);
    skip("NAV-DOP malformed");
    return;
  }
  last_dop_ = *dop;
}

void UbxRecordDecoder::handleNavPvt(const UbxFrame& frame, std::vector<LogRecord>& out) {
  const auto pvt = parseNavPvt(frame.payload);
  if (!pvt) {
    problem(frame.offset, pvt.refusal().reason);
    skip("NAV-PVT malformed");
    return;
  }
  ++summary_.carrier_solutions[static_cast<int>(pvt->carrier)];
  if (!last_epoch_time_ && pvt->valid_date && pvt->valid_time) {
    if (const auto t = gpsTimeFromUtcCalendar(pvt->utc)) utc_reference_ = t;
  }
  if (options_.fix_source != FixSource::NavPvt) return;
  const auto reference = referenceTime();
  if (!reference) {
    skip("NAV-PVT before the receiver's time was known");
    return;
  }
  std::optional<double> hdop;
  if (last_dop_ && last_dop_->itow_ms == pvt->itow_ms) hdop = last_dop_->hdop;
  auto fix = navPvtToFix(*pvt, *reference, hdop, options_.fix);
  if (!fix) {
    skip(fix.refusal().reason);
    return;
  }
  if (last_fix_time_ && fix->time <= *last_fix_time_) {
    problem(frame.offset, fmt::format("NAV-PVT time {} s is not after the previous fix's", toSeconds(fix->time)));
    skip("NAV-PVT not after the previous fix");
    return;
  }
  last_fix_time_ = fix->time;
  out.emplace_back(std::move(*fix));
  ++summary_.fixes;
}

UbxDecodeSummary UbxRecordDecoder::summary() const {
  UbxDecodeSummary s = summary_;
  s.frames = frames_.stats();
  for (const auto& [reason, n] : builder_.summary().skipped) s.skipped["signal: " + reason] += n;
  return s;
}

}  // namespace canyon
