#include "idl/conversions/system_code.h"

#include "idl/canyon.h"

namespace canyon::wire {

static_assert(canyon_v1_SYSTEM_GPS == static_cast<int>(GnssSystem::GPS));
static_assert(canyon_v1_SYSTEM_GLONASS == static_cast<int>(GnssSystem::GLONASS));
static_assert(canyon_v1_SYSTEM_GALILEO == static_cast<int>(GnssSystem::Galileo));
static_assert(canyon_v1_SYSTEM_BEIDOU == static_cast<int>(GnssSystem::BeiDou));
static_assert(canyon_v1_NUM_SYSTEMS == kNumSystems);

std::uint8_t systemCode(GnssSystem system) { return static_cast<std::uint8_t>(index(system)); }

std::optional<GnssSystem> systemFromCode(std::uint8_t code) {
  if (code >= kNumSystems) return std::nullopt;
  return kAllSystems[code];
}

}  // namespace canyon::wire
