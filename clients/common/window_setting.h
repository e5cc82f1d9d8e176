#pragma once
// A window as users write it and the wire carries it: seconds (>= 0), or "batch" (unbounded).
#include <optional>
#include <string>
#include <string_view>

namespace canyon {

struct WindowSetting {
  bool batch = false;
  double seconds = 0;  // ignored when batch
};

// "batch", or a finite number of seconds >= 0 ("30", "2.5"). nullopt for anything else.
std::optional<WindowSetting> parseWindowSetting(std::string_view text);

// "batch" or the seconds in their shortest form followed by " s" ("30 s", "2.5 s").
std::string describeWindow(const WindowSetting& window);

}  // namespace canyon
