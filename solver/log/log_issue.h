#pragma once
// A problem found in a log: where (source name and 1-based line; 0 when it concerns the whole
// file), how bad, and why. Readers collect issues instead of throwing on bad content.
#include <string>

namespace canyon {

enum class IssueSeverity {
  Error,    // the record (or satellite) was dropped
  Warning,  // the record was kept; the issue is a note for the user
};

struct LogIssue {
  std::string source;
  int line = 0;
  IssueSeverity severity = IssueSeverity::Error;
  std::string reason;
};

// "source:line: error: reason" (or "warning"); the ":line" part is left out when line is 0.
std::string describe(const LogIssue& i);

}  // namespace canyon
