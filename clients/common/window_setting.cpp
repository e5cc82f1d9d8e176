#include "clients/common/window_setting.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace canyon {

std::optional<WindowSetting> parseWindowSetting(std::string_view text) {
  if (text == "batch") return WindowSetting{true, 0};
  double seconds = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), seconds);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(seconds) || seconds < 0)
    return std::nullopt;
  return WindowSetting{false, seconds};
}

std::string describeWindow(const WindowSetting& window) {
  return window.batch ? std::string("batch") : fmt::format("{} s", window.seconds);
}

}  // namespace canyon
