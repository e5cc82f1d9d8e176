#include "clients/sim/speed_profile.h"

#include <algorithm>
#include <cmath>

namespace canyon::sim {
namespace {
// A speed change takes at least this long, so that tiny changes do not become jerks.
constexpr double kMinChangeS = 1.0;

double changeDuration(double v0, double target, double peak) {
  return std::max(2 * std::abs(target - v0) / peak, kMinChangeS);
}
}  // namespace

void SpeedProfile::add(double duration, double dv) {
  if (!(duration > 0)) return;
  const Phase p{t_end_, duration, s_end_, v_end_, dv};
  phases_.push_back(p);
  const MotionAlongPath end = evaluate(p, duration);
  t_end_ += duration;
  s_end_ = end.s;
  v_end_ = v_end_ + dv;  // exact, not through the trigonometry
}

void SpeedProfile::hold(double duration) { add(duration, 0); }

void SpeedProfile::cruise(double distance) {
  if (v_end_ > 0 && distance > 0) add(distance / v_end_, 0);
}

double SpeedProfile::changeDistance(double v0, double target, double peak) {
  // The pulse has mean acceleration peak / 2, so T = 2 |dv| / peak, and the mean speed is the
  // average of the end speeds (the pulse is symmetric).
  if (target == v0) return 0;
  return 0.5 * (v0 + target) * changeDuration(v0, target, peak);
}

void SpeedProfile::change(double target, double peak) {
  if (target != v_end_) add(changeDuration(v_end_, target, peak), target - v_end_);
}

void SpeedProfile::changeOver(double target, double distance) {
  const double mean_speed = 0.5 * (v_end_ + target);
  if (mean_speed > 0 && distance > 0) add(distance / mean_speed, target - v_end_);
}

MotionAlongPath SpeedProfile::evaluate(const Phase& p, double tau) {
  const double T = p.duration;
  const double x = 2 * M_PI * tau / T;
  MotionAlongPath m;
  m.v = p.v0 + p.dv * (tau / T - std::sin(x) / (2 * M_PI));
  m.a = p.dv / T * (1 - std::cos(x));
  m.s = p.s0 + p.v0 * tau + p.dv * (tau * tau / (2 * T) - T * (1 - std::cos(x)) / (4 * M_PI * M_PI));
  return m;
}

MotionAlongPath SpeedProfile::at(double t) const {
  if (phases_.empty() || t <= 0) return {0, phases_.empty() ? 0 : phases_.front().v0, 0};
  if (t >= t_end_) return {s_end_ + v_end_ * (t - t_end_), v_end_, 0};
  auto it = std::upper_bound(phases_.begin(), phases_.end(), t,
                             [](double value, const Phase& p) { return value < p.t0; });
  const Phase& p = *(it - 1);
  return evaluate(p, std::min(t - p.t0, p.duration));
}

}  // namespace canyon::sim
