#include "clients/common/progress_meter.h"

#include <fmt/format.h>

#include <algorithm>

namespace canyon {

ProgressMeter::ProgressMeter(std::FILE* out, bool terminal, std::string label)
    : out_(out), terminal_(terminal), label_(std::move(label)) {}

std::string progressBar(std::size_t done, std::size_t total, int width) {
  const double fraction = total == 0 ? 1.0 : std::min(1.0, static_cast<double>(done) / static_cast<double>(total));
  const int filled = static_cast<int>(fraction * width);
  std::string bar = "[";
  for (int i = 0; i < width; ++i) bar += i < filled ? '=' : (i == filled ? '>' : ' ');
  bar += "]";
  return fmt::format("{} {:3d}%", bar, static_cast<int>(fraction * 100.0));
}

void ProgressMeter::update(const StreamProgress& p) {
  const double speed = p.wall_seconds > 0 ? p.data_seconds / p.wall_seconds : 0.0;
  const std::string figures = fmt::format("{}/{} epochs, {:.1f} s of data in {:.1f} s ({:.1f}x real time)",
                                          p.epochs_sent, p.epochs_total, p.data_seconds, p.wall_seconds, speed);
  if (terminal_) {
    std::fprintf(out_, "\r%s %s %s\033[K", label_.c_str(), progressBar(p.epochs_sent, p.epochs_total, 30).c_str(),
                 figures.c_str());
    std::fflush(out_);
    drawn_ = true;
    return;
  }
  const int decile = p.epochs_total == 0 ? 10 : static_cast<int>(10 * p.epochs_sent / p.epochs_total);
  if (decile == last_decile_) return;
  last_decile_ = decile;
  std::fprintf(out_, "%s: %d%%: %s\n", label_.c_str(), decile * 10, figures.c_str());
  std::fflush(out_);
}

void ProgressMeter::finish() {
  if (terminal_ && drawn_) std::fprintf(out_, "\n");
  drawn_ = false;
}

}  // namespace canyon
