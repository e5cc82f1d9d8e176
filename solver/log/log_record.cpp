#include "solver/log/log_record.h"

#include <type_traits>

namespace canyon {

// recordKind() maps the variant index straight onto RecordKind.
static_assert(std::is_same_v<std::variant_alternative_t<0, LogRecord>, ImuSample>);
static_assert(std::is_same_v<std::variant_alternative_t<1, LogRecord>, PseudorangeEpoch>);
static_assert(std::is_same_v<std::variant_alternative_t<2, LogRecord>, PositionFix>);
static_assert(std::is_same_v<std::variant_alternative_t<3, LogRecord>, GroundTruth>);
static_assert(std::is_same_v<std::variant_alternative_t<4, LogRecord>, OdometrySample>);
static_assert(std::variant_size_v<LogRecord> == kNumRecordKinds);

GpsNanos recordTime(const LogRecord& r) {
  return std::visit([](const auto& sample) { return sample.time; }, r);
}

RecordKind recordKind(const LogRecord& r) {
  return static_cast<RecordKind>(r.index());
}

std::string_view recordTag(RecordKind kind) {
  switch (kind) {
    case RecordKind::Imu: return "IMU";
    case RecordKind::Gnss: return "GNSS";
    case RecordKind::Fix: return "FIX";
    case RecordKind::Truth: return "TRUTH";
    case RecordKind::Odometry: return "ODOM";
  }
  return "?";
}

}  // namespace canyon
