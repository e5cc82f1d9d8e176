#pragma once
// The wire's system octet (SYSTEM_* in idl/canyon.idl) and the solver's GnssSystem: the IDL numbers
// the systems as GnssSystem does (system_code.cpp guards that). systemFromCode() returns nullopt
// for a code this build does not know (a newer peer), so the receiver can refuse the sample.
#include <cstdint>
#include <optional>

#include "solver/gnss/system.h"

namespace canyon::wire {

std::uint8_t systemCode(GnssSystem system);
std::optional<GnssSystem> systemFromCode(std::uint8_t code);

}  // namespace canyon::wire
