#pragma once
// Time order in a log: each record kind (IMU, GNSS, FIX, TRUTH, ODOM) has its own clock and its times
// must strictly increase. An equal time is a duplicate record, an earlier one a step backwards;
// both are rejected. Kinds may interleave freely.
#include <array>
#include <optional>
#include <string>

#include "solver/log/log_record.h"

namespace canyon {

class RecordClocks {
 public:
  // Why a record of `kind` at time t may not follow the records accepted so far (nullopt: it may).
  std::optional<std::string> problem(RecordKind kind, GpsNanos t) const;
  // Records t as the latest accepted time of `kind`.
  void accept(RecordKind kind, GpsNanos t);

 private:
  std::array<std::optional<GpsNanos>, kNumRecordKinds> latest_;
};

}  // namespace canyon
