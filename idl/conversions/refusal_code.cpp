#include "idl/conversions/refusal_code.h"

#include "idl/canyon.h"

namespace canyon::wire {

// RefusalCode numbers its values as the IDL does; these guard that.
static_assert(static_cast<int>(RefusalCode::InvalidValue) == canyon_v1_DIAGNOSTIC_INVALID_VALUE);
static_assert(static_cast<int>(RefusalCode::UnknownCode) == canyon_v1_DIAGNOSTIC_UNKNOWN_CODE);
static_assert(static_cast<int>(RefusalCode::BadCount) == canyon_v1_DIAGNOSTIC_BAD_COUNT);
static_assert(static_cast<int>(RefusalCode::BadVehicleId) == canyon_v1_DIAGNOSTIC_BAD_VEHICLE_ID);
static_assert(static_cast<int>(RefusalCode::OutOfOrder) == canyon_v1_DIAGNOSTIC_OUT_OF_ORDER);
static_assert(static_cast<int>(RefusalCode::Duplicate) == canyon_v1_DIAGNOSTIC_DUPLICATE);
static_assert(static_cast<int>(RefusalCode::RejectedByModel) == canyon_v1_DIAGNOSTIC_REJECTED_BY_MODEL);
static_assert(static_cast<int>(RefusalCode::LimitReached) == canyon_v1_DIAGNOSTIC_LIMIT_REACHED);

std::int32_t diagnosticCode(RefusalCode code) { return static_cast<std::int32_t>(code); }

}  // namespace canyon::wire
