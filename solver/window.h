#pragma once
// Window: how much history a factor-graph smoother keeps, a number of seconds (>= 0) or batch (all
// of it). The one text form users write and read, wherever it is written (ctl, the server's
// options, canyon-offline, the YAML config): "batch" or a finite number of seconds >= 0 ("30",
// "2.5"). "inf" is not a window: it is refused with a hint to write "batch".
// The smoothers carry it too (SmootherOptions::window, Smoother::window()); where arithmetic
// needs a number, seconds() is infinity for batch, and ofSeconds() takes that form back.
#include <string>
#include <string_view>

namespace canyon {

class Window {
 public:
  static Window batch() { return Window(true, 0); }
  // Infinity is batch; throws std::invalid_argument for NaN, a negative or -infinity (a caller
  // that built a window from a number it did not check).
  static Window ofSeconds(double seconds);
  // The text form; anything else is a configuration error: std::invalid_argument naming the text
  // and the rule.
  static Window parse(std::string_view text);

  bool isBatch() const { return batch_; }
  double seconds() const;  // infinity when batch
  // "batch" or the seconds in their shortest form followed by " s" ("30 s", "2.5 s").
  std::string label() const;

  bool operator==(const Window& o) const { return batch_ == o.batch_ && seconds_ == o.seconds_; }
  bool operator!=(const Window& o) const { return !(*this == o); }

 private:
  Window(bool batch, double seconds) : batch_(batch), seconds_(seconds) {}
  bool batch_;
  double seconds_;  // 0 when batch
};

}  // namespace canyon
