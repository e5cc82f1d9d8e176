#include "solver/estimation/strapdown_alignment.h"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "solver/geodesy.h"
#include "solver/ins/so3.h"

namespace canyon {
namespace {

// Heading of the body x axis in a level frame, from east towards north (as ins::localAttitude).
double headingOf(const Mat3& body_to_level) { return std::atan2(body_to_level(1, 0), body_to_level(0, 0)); }

}  // namespace

void StrapdownAlignment::addImu(const ImuSample& s) {
  if (!recent_.empty()) {
    const ImuSample& previous = recent_.back();
    carried_ = ins::retract(carried_, (previous.angular_rate - rest_rate_) * secondsBetween(previous.time, s.time));
  }
  recent_.push_back(s);
  const GpsNanos oldest = s.time - fromSeconds(options_.standstill_s);
  while (static_cast<int>(recent_.size()) > options_.rest.min_samples && recent_.front().time < oldest)
    recent_.pop_front();
  detectStandstill();
}

void StrapdownAlignment::detectStandstill() {
  if (!last_position_ || secondsBetween(recent_.front().time, recent_.back().time) < options_.standstill_s) return;
  const std::vector<ImuSample> window(recent_.begin(), recent_.end());
  const ins::StaticAlignmentResult r = ins::alignStatic(window, *last_position_, 0.0, options_.rest);
  if (!r.alignment) {  // visibly moving (turning, bumps): the next quiet second may be a standstill
    at_rest_ = false;
    may_start_rest_ = true;
    return;
  }
  // A smooth straight start passes the spread tests, but its force leaves the standstill's: the
  // standstill ends there, and no new one starts before the vehicle has visibly moved.
  if (at_rest_ && (r.alignment->mean_force - rest_force_).norm() > options_.max_force_drift) {
    at_rest_ = false;
    may_start_rest_ = false;
    return;
  }
  if (!at_rest_) {
    if (!may_start_rest_) return;
    // The carried frame restarts at heading 0: track points from before were carried in another.
    track_.clear();
    rest_force_ = r.alignment->mean_force;
  }
  at_rest_ = true;
  rest_ = r.alignment;
  rest_position_ = *last_position_;
  rest_rate_ = r.alignment->gyro_bias + r.alignment->attitude.transpose() * ins::earthRotationEcef();
  carried_ = ins::localAttitude(r.alignment->roll, r.alignment->pitch, 0.0);
}

std::optional<AlignedStart> StrapdownAlignment::addPosition(GpsNanos time, const Vec3& position, double sigma) {
  last_position_ = position;
  if (recent_.empty()) {
    waiting_for_ = "the first IMU sample";
    return std::nullopt;
  }
  track_.push_back({time, position, sigma, headingOf(carried_)});
  while (track_.size() > 1 && track_.front().time < time - fromSeconds(options_.heading_baseline_s)) track_.pop_front();
  const TrackPoint& first = track_.front();
  const Mat3 enu_to_ecef = enuToEcefRotation(position);
  const Vec3 moved = position - first.position;
  const Vec3 moved_enu = enu_to_ecef.transpose() * moved;
  const double distance = std::hypot(moved_enu.x(), moved_enu.y());
  const double seconds = secondsBetween(first.time, time);
  const double noise = std::hypot(first.sigma, sigma);
  const double needed = std::max(options_.min_distance, options_.min_distance_sigmas * noise);
  if (seconds <= 0 || distance < needed || distance / seconds < options_.min_speed) {
    waiting_for_ = fmt::format("the GNSS track to give the heading: {:.1f} m in {:.1f} s, {:.1f} m at {:.1f} m/s needed{}",
                               distance, seconds, needed, options_.min_speed,
                               rest_ ? "" : " (no standstill seen yet)");
    return std::nullopt;
  }
  // The carried attitude's mean heading over the baseline is what the track's direction measured.
  double sin_sum = 0, cos_sum = 0;
  for (const TrackPoint& p : track_) {
    sin_sum += std::sin(p.carried_heading);
    cos_sum += std::cos(p.carried_heading);
  }
  const double offset = std::atan2(moved_enu.y(), moved_enu.x()) - std::atan2(sin_sum, cos_sum);
  const Mat3 turn = Eigen::AngleAxisd(offset, Vec3::UnitZ()).toRotationMatrix();

  AlignedStart a;
  a.attitude = ins::orthonormalize(enu_to_ecef * turn * carried_);
  a.velocity = moved / seconds;
  a.from_standstill = rest_.has_value();
  const double level = rest_ ? options_.level_sigma_rest : options_.level_sigma_unknown;
  const double bias = rest_ ? options_.gyro_bias_sigma_rest : options_.gyro_bias_sigma_unknown;
  const double heading = std::hypot(std::max(options_.min_heading_sigma, std::atan2(noise, distance)), bias * seconds);
  a.attitude_sigmas = Vec3(level, level, std::min(heading, M_PI));
  a.gyro_bias_sigmas.setConstant(bias);
  if (rest_) {
    // The rate at rest less the Earth's rotation, now that the standstill's heading is known.
    const Mat3 rest_attitude = enuToEcefRotation(rest_position_) * turn * ins::localAttitude(rest_->roll, rest_->pitch, 0);
    a.gyro_bias = rest_rate_ - rest_attitude.transpose() * ins::earthRotationEcef();
  }
  waiting_for_.clear();
  return a;
}

}  // namespace canyon
