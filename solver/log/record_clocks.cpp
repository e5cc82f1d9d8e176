#include "solver/log/record_clocks.h"

#include <fmt/format.h>

namespace canyon {

std::optional<std::string> RecordClocks::problem(RecordKind kind, GpsNanos t) const {
  const auto& latest = latest_[static_cast<int>(kind)];
  if (!latest) return std::nullopt;
  const std::string_view tag = recordTag(kind);
  if (t == *latest) {
    return fmt::format("{} time {} repeats the previous {} time (duplicate record)", tag, t, tag);
  }
  if (t < *latest) {
    return fmt::format("{} time {} is before the previous {} time {} (time going backwards)", tag,
                       t, tag, *latest);
  }
  return std::nullopt;
}

void RecordClocks::accept(RecordKind kind, GpsNanos t) { latest_[static_cast<int>(kind)] = t; }

}  // namespace canyon
