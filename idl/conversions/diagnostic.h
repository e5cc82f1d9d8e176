#pragma once
// Building the Diagnostic sample that reports a rejected input (see Decoded<T>): which topic, which
// vehicle and sample, the DIAGNOSTIC_* code and the reason (cut to the wire's 256 characters).
#include <cstdint>
#include <string_view>

#include "idl/canyon.h"
#include "idl/conversions/decoded.h"
#include "idl/owned_sample.h"

namespace canyon {

// seq: the Diagnostic writer's own sequence number. A vehicle id too long for the wire (it cannot
// come from a decoded sample) is cut to fit.
OwnedSample<canyon_v1_Diagnostic> makeDiagnostic(std::string_view topic, const WireHeader& sample,
                                                 std::int32_t code, std::string_view reason,
                                                 std::uint64_t seq);

template <class T>
OwnedSample<canyon_v1_Diagnostic> makeDiagnostic(std::string_view topic, const Decoded<T>& rejected,
                                                 std::uint64_t seq) {
  return makeDiagnostic(topic, rejected.header(), rejected.code(), rejected.reason(), seq);
}

}  // namespace canyon
