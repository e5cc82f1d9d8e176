// Fuzz target: the estimator configuration (config/canyon.yaml) from any text. A bad file is
// refused with an exception that names the key; a crash, a sanitizer report or an exception of
// another kind escaping is a bug.
#include <cstdint>
#include <exception>
#include <string>

#include "solver/core/estimator_options.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    canyon::parseEstimatorOptions(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const std::exception&) {
  }
  return 0;
}
