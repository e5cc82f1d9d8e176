#pragma once
// Shared by the DDS tests: which domain to use, a partition of this test process's own (so runs
// in parallel, and other programs on the same domain, never match each other), vehicle ids, and
// the bit-exact comparison the round-trip tests need.
#include <dds/dds.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "idl/qos.h"

namespace canyon::test {

// $CANYON_DDS_DOMAIN, or 37.
dds_domainid_t testDomain();
// QoS options whose partition is unique to this process.
QosOptions isolatedOptions();
// "<tag>-<pid>", short enough for the wire's string<32>.
std::string vehicleId(const std::string& tag);

inline std::uint64_t bitsOf(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

}  // namespace canyon::test
