#include "solver/estimation/adaptive_window.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "solver/core/chi_square.h"

namespace canyon {
namespace {

// A part whose residuals are all zero would make the ratio infinite: its mean square is held
// at this floor (sigma units squared).
constexpr double kMeanSquareFloor = 1e-12;

AdaptiveWindowOptions checked(const AdaptiveWindowOptions& options) {
  if (const auto problem = options.problem()) throw std::invalid_argument("adaptive window: " + *problem);
  return options;
}

}  // namespace

std::string adaptiveWindowLabel(const AdaptiveWindowOptions& options) {
  return fmt::format("adaptive {:g}-{:g} s", options.min_s, options.max_s);
}

std::optional<std::string> AdaptiveWindowOptions::problem() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(min_s)) return fmt::format("min_s {} must be a positive number of seconds", min_s);
  if (!positive(max_s) || max_s < min_s) return fmt::format("max_s {} must be a number of seconds >= min_s {}", max_s, min_s);
  if (!positive(step_s)) return fmt::format("step_s {} must be a positive number of seconds", step_s);
  if (!positive(recent_s) || recent_s >= min_s)
    return fmt::format("recent_s {} must be positive and below min_s {} (the shortest window needs an older part to "
                       "test against)", recent_s, min_s);
  if (!(false_alarm > 0 && false_alarm < 1)) return fmt::format("false_alarm {} must be in (0, 1)", false_alarm);
  return std::nullopt;
}

std::vector<double> whitenedResiduals(const EpochResiduals& r) {
  std::vector<double> out;
  for (const SatelliteResidual& s : r.satellites)
    if (s.sigma > 0) out.push_back(s.residual / s.sigma);
  if (r.satellites.empty() && !r.fix_covariance.isZero()) {
    const Eigen::LLT<Mat3> llt(r.fix_covariance);
    if (llt.info() == Eigen::Success) {
      const Vec3 z = llt.matrixL().solve(r.fix);
      out.assign(z.data(), z.data() + 3);
    }
  }
  return out;
}

AdaptiveWindow::AdaptiveWindow(const AdaptiveWindowOptions& options)
    : options_(checked(options)), window_(Window::ofSeconds(options.max_s)) {}

bool AdaptiveWindow::consistent(double length_s, double recent_mean_square, int recent_count) const {
  const GpsNanos newest = epochs_.back().time;
  const GpsNanos from = newest - static_cast<GpsNanos>(std::llround(length_s * kNanosPerSecond));
  const GpsNanos recent_from = newest - static_cast<GpsNanos>(std::llround(options_.recent_s * kNanosPerSecond));
  double sum = 0;
  int count = 0;
  for (const Epoch& e : epochs_)
    if (e.time >= from && e.time <= recent_from) { sum += e.sum_squares; count += e.count; }
  if (count == 0) return true;  // nothing older to disagree with
  const double older = std::max(sum / count, kMeanSquareFloor);
  const double sigma = std::sqrt(2.0 / recent_count + 2.0 / count);
  return std::abs(std::log(recent_mean_square / older)) <= normalUpperQuantile(options_.false_alarm / 2) * sigma;
}

Window AdaptiveWindow::addEpoch(const EpochResult& epoch) {
  if (!epoch.accepted() || epoch.late) return window_;
  return addEpoch(epoch.time, whitenedResiduals(epoch.residuals));
}

Window AdaptiveWindow::addEpoch(GpsNanos time, const std::vector<double>& whitened) {
  if (!epochs_.empty() && time <= epochs_.back().time) return window_;
  Epoch epoch{time, 0, 0};
  for (double z : whitened)
    if (std::isfinite(z)) { epoch.sum_squares += z * z; ++epoch.count; }
  if (epoch.count == 0) return window_;
  epochs_.push_back(epoch);
  const GpsNanos kept_from = time - static_cast<GpsNanos>(std::llround(options_.max_s * kNanosPerSecond));
  while (epochs_.front().time < kept_from) epochs_.pop_front();

  const GpsNanos recent_from = time - static_cast<GpsNanos>(std::llround(options_.recent_s * kNanosPerSecond));
  double recent_sum = 0;
  int recent_count = 0;
  for (auto it = epochs_.rbegin(); it != epochs_.rend() && it->time > recent_from; ++it) {
    recent_sum += it->sum_squares;
    recent_count += it->count;
  }
  const double recent = std::max(recent_sum / recent_count, kMeanSquareFloor);
  // Longest first: max_s, max_s - step_s, ..., down to min_s, which is kept when none agrees.
  double chosen = options_.min_s;
  for (double length = options_.max_s; length > options_.min_s; length -= options_.step_s)
    if (consistent(length, recent, recent_count)) { chosen = length; break; }
  window_ = Window::ofSeconds(chosen);
  return window_;
}

}  // namespace canyon
