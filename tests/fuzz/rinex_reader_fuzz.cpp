// Fuzz target: the RINEX 3 readers and the conversion to canyon epochs on any text. The input up
// to its first NUL byte is the navigation file, the rest the observation file (without a NUL the
// same text serves as both). Every bad line must become an issue that points at a line of its
// file; nothing else may happen (no crash, no sanitizer report, no exception).
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "clients/adapters/rinex_conversion.h"

namespace {

std::size_t lineCount(const std::string& text) {
  std::size_t lines = 1;
  for (char c : text) lines += c == '\n';
  return lines;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string nav_text = input.substr(0, nul);
  const std::string obs_text = nul == std::string::npos ? input : input.substr(nul + 1);
  std::istringstream nav_in(nav_text), obs_in(obs_text);
  const std::vector<canyon::RinexNavigation> nav{canyon::readRinexNavigation(nav_in, "nav")};
  const canyon::RinexConversion conversion = canyon::convertRinex(obs_in, "obs", nav);
  for (const canyon::LogIssue& issue : conversion.summary.issues) {
    const std::size_t lines = lineCount(issue.source == "nav" ? nav_text : obs_text);
    if (issue.line < 0 || static_cast<std::size_t>(issue.line) > lines) std::abort();
  }
  return 0;
}
