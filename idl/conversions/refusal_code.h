#pragma once
// The solver's RefusalCode as the wire's Diagnostic.code (DIAGNOSTIC_* in idl/canyon.idl).
#include <cstdint>

#include "solver/refusal.h"

namespace canyon::wire {

std::int32_t diagnosticCode(RefusalCode code);

}  // namespace canyon::wire
