#pragma once
// Refusal: why an input was not used, as data (not an exception): a code saying which rule it
// broke and a reason naming the input, the value and the rule. The server publishes it as a
// Diagnostic (the codes are the wire's DIAGNOSTIC_* numbers, guarded by
// idl/conversions/refusal_code.cpp) and counts it per topic. Exceptions are for programming and
// configuration errors (docs/architecture.md, "Errors").
#include <cstdint>
#include <string>

namespace canyon {

enum class RefusalCode : std::int32_t {
  InvalidValue = 1,     // non-finite or out-of-range number
  UnknownCode = 2,      // unknown system / estimator / command code
  BadCount = 3,         // a count over its bound, or empty when not allowed
  BadVehicleId = 4,     // empty or unknown vehicle id
  OutOfOrder = 5,       // older than what was already processed
  Duplicate = 6,        // the same sample (or satellite) twice
  RejectedByModel = 7,  // well formed, refused by an estimator
  LimitReached = 8,     // a limit was reached (e.g. vehicles served)
};

struct Refusal {
  RefusalCode code = RefusalCode::InvalidValue;
  std::string reason;
};

}  // namespace canyon
