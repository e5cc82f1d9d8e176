#pragma once
// ProgressMeter: shows how far a stream has got. On a terminal, one bar redrawn in place; on
// anything else (a log file, a pipe, CI), a plain line at every 10 % so logs stay readable.
#include <cstdio>
#include <string>

#include "clients/common/log_streamer.h"

namespace canyon {

class ProgressMeter {
 public:
  // `out` is usually stderr; terminal is whether it is one (isatty).
  ProgressMeter(std::FILE* out, bool terminal, std::string label);
  void update(const StreamProgress& p);
  void finish();  // ends the bar's line on a terminal

 private:
  std::FILE* out_;
  bool terminal_;
  std::string label_;
  int last_decile_ = -1;
  bool drawn_ = false;
};

// "[=======>      ]  52%" style text, for tests and for the bar itself.
std::string progressBar(std::size_t done, std::size_t total, int width);

}  // namespace canyon
