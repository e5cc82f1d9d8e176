#include "test_support.h"

#include <unistd.h>

#include <cstdlib>
#include <string>

namespace canyon::test {

dds_domainid_t testDomain() {
  if (const char* env = std::getenv("CANYON_DDS_DOMAIN"); env && *env) {
    return static_cast<dds_domainid_t>(std::stoul(env));
  }
  return 37;
}

QosOptions isolatedOptions() {
  QosOptions options;
  options.partition = "canyon_test_" + std::to_string(::getpid());
  return options;
}

std::string vehicleId(const std::string& tag) { return tag + "-" + std::to_string(::getpid()); }

}  // namespace canyon::test
