#include "solver/log/log_issue.h"

#include <fmt/format.h>

namespace canyon {

std::string describe(const LogIssue& i) {
  const char* severity = i.severity == IssueSeverity::Error ? "error" : "warning";
  if (i.line <= 0) return fmt::format("{}: {}: {}", i.source, severity, i.reason);
  return fmt::format("{}:{}: {}: {}", i.source, i.line, severity, i.reason);
}

}  // namespace canyon
