#pragma once
// Why the server did not use an input sample: a DIAGNOSTIC_* code (idl/canyon.idl) and a reason
// naming the sample and the rule it broke. Published as a Diagnostic and counted per topic.
#include <cstdint>
#include <string>

namespace canyon {

struct Rejection {
  std::int32_t code = 0;
  std::string reason;
};

}  // namespace canyon
