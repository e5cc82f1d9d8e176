// Fuzz target: the simulator's scenario file (config/scenarios/) from any text: refused with an
// exception naming the line and key, or accepted and validated; nothing else.
#include <cstdint>
#include <exception>
#include <string>

#include "clients/sim/scenario_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    canyon::parseScenario(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const std::exception&) {
  }
  return 0;
}
