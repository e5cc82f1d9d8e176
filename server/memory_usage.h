#pragma once
// Resident memory of this process, from /proc/self/statm (Linux). 0 when it cannot be read.
#include <cstdint>

namespace canyon {

std::uint64_t residentMemoryBytes();

}  // namespace canyon
