// Fuzz target: the canonical log reader (docs/log-format.md) on any text. Every line is either a
// record or an issue with its line number; nothing else may happen (no crash, no sanitizer report,
// no exception: the reader reports bad lines, it does not throw).
#include <cstdint>
#include <cstdlib>
#include <sstream>

#include "solver/log/log_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  const canyon::Log log = canyon::readLog(in, "fuzz");
  std::size_t lines = 1;
  for (std::size_t i = 0; i < size; ++i) lines += data[i] == '\n';
  for (const canyon::LogIssue& issue : log.issues)
    if (issue.line < 0 || static_cast<std::size_t>(issue.line) > lines) std::abort();  // an issue must point at a line of the input
  return 0;
}
