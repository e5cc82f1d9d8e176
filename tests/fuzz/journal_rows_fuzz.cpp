// Fuzz target: the decoding of one journal row (server/journal.h) from its kind and payload, as a
// restarted server reads them. The first byte picks the kind (0-6, 6 being unknown), the rest is
// the payload. A row either decodes or is refused with a reason; what decodes must encode back to a
// payload that decodes to the same bits (what the server writes it reads back exactly).
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "server/journal.h"

namespace {

bool sameBits(const canyon::JournalEntry& a, const canyon::JournalEntry& b) {
  if (a.index() != b.index()) return false;
  if (const auto* x = std::get_if<canyon::SequencedImu>(&a)) {
    const auto& y = std::get<canyon::SequencedImu>(b);
    return x->sample.time == y.sample.time &&
           std::memcmp(x->sample.specific_force.data(), y.sample.specific_force.data(), 3 * sizeof(double)) == 0 &&
           std::memcmp(x->sample.angular_rate.data(), y.sample.angular_rate.data(), 3 * sizeof(double)) == 0;
  }
  if (const auto* x = std::get_if<canyon::GnssEpoch>(&a)) {
    const auto& y = std::get<canyon::GnssEpoch>(b);
    if (x->time() != y.time() || x->data.index() != y.data.index()) return false;
    if (const auto* p = std::get_if<canyon::PseudorangeEpoch>(&x->data)) {
      const auto& q = std::get<canyon::PseudorangeEpoch>(y.data);
      if (p->observations.size() != q.observations.size()) return false;
      for (std::size_t i = 0; i < p->observations.size(); ++i)
        if (std::memcmp(&p->observations[i].pseudorange, &q.observations[i].pseudorange, sizeof(double)) != 0)
          return false;
      return true;
    }
    const auto& f = std::get<canyon::PositionFix>(x->data);
    return std::memcmp(f.position.data(), std::get<canyon::PositionFix>(y.data).position.data(), 3 * sizeof(double)) == 0;
  }
  if (const auto* x = std::get_if<canyon::SequencedOdometry>(&a)) {
    const auto& y = std::get<canyon::SequencedOdometry>(b);
    return x->sample.time == y.sample.time &&
           std::memcmp(&x->sample.speed, &y.sample.speed, sizeof(double)) == 0 &&
           std::memcmp(&x->sample.yaw_rate, &y.sample.yaw_rate, sizeof(double)) == 0;
  }
  if (const auto* x = std::get_if<canyon::ControlOrder>(&a)) {
    const auto& y = std::get<canyon::ControlOrder>(b);
    if (x->command != y.command || x->estimator != y.estimator || x->window.has_value() != y.window.has_value())
      return false;
    if (!x->window) return true;
    const double a = x->window->seconds(), b = y.window->seconds();
    return x->window->isBatch() == y.window->isBatch() && std::memcmp(&a, &b, sizeof(double)) == 0;
  }
  return std::get<canyon::PublishedMark>(a).tally == std::get<canyon::PublishedMark>(b).tally;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::int64_t kind = data[0] % 7;
  const std::string body(reinterpret_cast<const char*>(data + 1), size - 1);
  const auto entry = canyon::journalEntryFromRow(kind, 7, body, "fuzz");
  if (!entry) {
    if (entry.reason().empty()) std::abort();  // a refusal always says why
    return 0;
  }
  std::string again;
  if (const auto* order = std::get_if<canyon::ControlOrder>(&*entry)) {
    again = canyon::journalBody(*order);
  } else if (const auto* imu = std::get_if<canyon::SequencedImu>(&*entry)) {
    again = canyon::journalBody(canyon::AlignedSample{*imu});
  } else if (const auto* epoch = std::get_if<canyon::GnssEpoch>(&*entry)) {
    again = canyon::journalBody(canyon::AlignedSample{*epoch});
  } else if (const auto* odometry = std::get_if<canyon::SequencedOdometry>(&*entry)) {
    again = canyon::journalBody(canyon::AlignedSample{*odometry});
  } else if (const auto& tally = std::get<canyon::PublishedMark>(*entry).tally) {
    again = canyon::tallyBody(*tally);
  } else {
    return 0;
  }
  const auto reread = canyon::journalEntryFromRow(kind, 7, again, "fuzz");
  if (!reread || !sameBits(*entry, *reread)) std::abort();
  return 0;
}
