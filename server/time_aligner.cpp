#include "server/time_aligner.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>


namespace canyon {
namespace {

constexpr std::size_t kRememberedEpochs = 256;  // per vehicle, for telling duplicates from late epochs

WallClock::duration toDuration(double seconds) {
  return std::chrono::duration_cast<WallClock::duration>(std::chrono::duration<double>(seconds));
}

}  // namespace

TimeAligner::TimeAligner(AlignmentOptions options) : options_(options) {}

template <class Held>
std::optional<Refusal> TimeAligner::hold(const char* what, const Held& sample, const std::optional<GpsNanos>& last_released,
                                         std::map<GpsNanos, Held>& held, WallClock::time_point now) {
  if (!first_seen_) first_seen_ = now;
  const GpsNanos t = sample.sample.time;
  if (auto future = fromTheFuture(what, t)) return future;
  if ((last_released && t == *last_released) || held.count(t)) {
    return Refusal{RefusalCode::Duplicate,
                   fmt::format("{} sample at {:.3f} s has the time of one already received", what, toSeconds(t))};
  }
  if (processed_until_ && t <= *processed_until_) {
    return Refusal{RefusalCode::OutOfOrder,
                   fmt::format("{} sample at {:.3f} s is not after {:.3f} s, up to which this vehicle's data "
                               "was already processed (it came too late to be sorted in)",
                               what, toSeconds(t), toSeconds(*processed_until_))};
  }
  held.emplace(t, sample);
  noteDataTime(t);
  return std::nullopt;
}

std::optional<Refusal> TimeAligner::fromTheFuture(std::string_view what, GpsNanos t) {
  const GpsNanos lead = fromSeconds(options_.max_lead_s);
  if (!newest_data_ || t <= *newest_data_ + lead || ahead_in_a_row_ >= options_.lead_confirmations) {
    ahead_in_a_row_ = 0;
    return std::nullopt;
  }
  ++ahead_in_a_row_;
  return Refusal{RefusalCode::InvalidValue,
                 fmt::format("{} at {:.3f} s is {:.3f} s after this vehicle's newest data ({:.3f} s), more than "
                             "alignment.max_lead_s = {} s: a time stamp from the future (taken only when {} such "
                             "come in a row, as the stream's new time)",
                             what, toSeconds(t), toSeconds(t - *newest_data_), toSeconds(*newest_data_),
                             options_.max_lead_s, options_.lead_confirmations + 1)};
}

void TimeAligner::noteDataTime(GpsNanos t) {
  if (!newest_data_ || t > *newest_data_) newest_data_ = t;
}

std::optional<Refusal> TimeAligner::addOdometry(const SequencedOdometry& odometry, WallClock::time_point now) {
  if (auto refused = hold("odometry", odometry, last_released_odometry_, odometry_, now)) return refused;
  noteOdometryTime(odometry.sample.time);
  return std::nullopt;
}

std::optional<Refusal> TimeAligner::addImu(const SequencedImu& imu, WallClock::time_point now) {
  if (auto refused = hold("IMU", imu, last_released_imu_, imu_, now)) return refused;
  noteImuTime(imu.sample.time);
  last_imu_arrival_ = now;
  return std::nullopt;
}

void TimeAligner::noteImuTime(GpsNanos t) {
  if (newest_imu_ && t <= *newest_imu_) return;
  if (newest_imu_) imu_interval_ = t - *newest_imu_;
  newest_imu_ = t;
}

void TimeAligner::noteOdometryTime(GpsNanos t) {
  if (!newest_odometry_ || t > *newest_odometry_) newest_odometry_ = t;
}

std::optional<Refusal> TimeAligner::addEpoch(GnssEpoch epoch, WallClock::time_point now) {
  if (!first_seen_) first_seen_ = now;
  const GpsNanos t = epoch.time();
  const GnssSource source = epoch.source();
  bool duplicate = recentlyReleased(source, t);
  for (auto [it, end] = pending_.equal_range(t); it != end && !duplicate; ++it)
    duplicate = it->second.epoch.source() == source;
  if (duplicate) {
    return Refusal{RefusalCode::Duplicate, fmt::format("{} at {:.3f} s has the time of one already received",
                                                       gnssSourceName(source), toSeconds(t))};
  }
  if (auto future = fromTheFuture(gnssSourceName(source), t)) return future;
  pending_.emplace(t, Pending{std::move(epoch), now});
  noteDataTime(t);
  return std::nullopt;
}

bool TimeAligner::ready(const Pending& p, WallClock::time_point now, bool holds_may_expire) const {
  const GpsNanos t = p.epoch.time();
  if (processed_until_ && t <= *processed_until_) return true;  // its IMU is all out already
  // Every sample stream the vehicle sends (IMU, odometry) has passed it by more than the reorder
  // window, so samples at or before t that were merely swapped in transit have arrived too.
  const auto passed = [&](const std::optional<GpsNanos>& newest) {
    return !newest || *newest > t + fromSeconds(options_.reorder_window_s);
  };
  if ((newest_imu_ || newest_odometry_) && passed(newest_imu_) && passed(newest_odometry_)) return true;
  if (!holds_may_expire) return false;
  const auto hold = toDuration(options_.imu_hold_s);
  if (now - p.arrival >= hold) return true;                     // waited long enough
  // While the IMU keeps up, a quiet IMU topic is a pause of the whole stream (its IMU is written
  // before it but may be taken after it): wait for it, up to the epoch's own hold.
  if (imuKeepsUp()) return false;
  const WallClock::time_point last_imu = last_imu_arrival_ ? *last_imu_arrival_ : *first_seen_;
  return now - last_imu >= hold;                                // no IMU (any more)
}

bool TimeAligner::imuKeepsUp() const {
  if (!newest_imu_) return false;
  if (!newest_released_epoch_) return true;
  const GpsNanos tolerance = std::max(fromSeconds(options_.reorder_window_s), imu_interval_);
  return *newest_imu_ + tolerance >= *newest_released_epoch_;
}

void TimeAligner::releaseImuUpTo(GpsNanos t, std::vector<AlignedSample>& out) {
  for (;;) {
    const bool imu = !imu_.empty() && imu_.begin()->first <= t;
    const bool odometry = !odometry_.empty() && odometry_.begin()->first <= t;
    if (!imu && !odometry) break;
    GpsNanos time;
    if (imu && (!odometry || imu_.begin()->first <= odometry_.begin()->first)) {
      time = imu_.begin()->first;
      out.emplace_back(std::move(imu_.begin()->second));
      imu_.erase(imu_.begin());
      last_released_imu_ = time;
    } else {
      time = odometry_.begin()->first;
      out.emplace_back(std::move(odometry_.begin()->second));
      odometry_.erase(odometry_.begin());
      last_released_odometry_ = time;
    }
    if (!processed_until_ || time > *processed_until_) processed_until_ = time;
  }
}

void TimeAligner::release(WallClock::time_point now, bool holds_may_expire, bool flush,
                          std::vector<AlignedSample>& out) {
  while (!pending_.empty()) {
    const auto it = pending_.begin();
    const bool overflow = pending_.size() > options_.max_pending_epochs;
    if (!flush && !overflow && !ready(it->second, now, holds_may_expire)) break;
    const GpsNanos t = it->first;
    releaseImuUpTo(t, out);
    if (!processed_until_ || t > *processed_until_) processed_until_ = t;
    if (!newest_released_epoch_ || t > *newest_released_epoch_) newest_released_epoch_ = t;
    rememberReleased(it->second.epoch.source(), t);
    out.emplace_back(std::move(it->second.epoch));
    pending_.erase(it);
  }
  if (flush) {
    releaseImuUpTo(std::numeric_limits<GpsNanos>::max(), out);
    return;
  }
  if ((newest_imu_ && !imu_.empty()) || (newest_odometry_ && !odometry_.empty())) {
    // Out of the reorder buffer once reorder_window_s older than the newest sample of every
    // stream the vehicle sends; never past an epoch still waiting (the samples after it must
    // follow it).
    GpsNanos limit = std::numeric_limits<GpsNanos>::max();
    if (newest_imu_) limit = std::min(limit, *newest_imu_ - fromSeconds(options_.reorder_window_s));
    if (newest_odometry_) limit = std::min(limit, *newest_odometry_ - fromSeconds(options_.reorder_window_s));
    if (!pending_.empty()) limit = std::min(limit, pending_.begin()->first);
    releaseImuUpTo(limit, out);
  }
  while (imu_.size() > options_.max_buffered_imu) releaseImuUpTo(imu_.begin()->first, out);
  while (odometry_.size() > options_.max_buffered_imu) releaseImuUpTo(odometry_.begin()->first, out);
}

std::optional<WallClock::time_point> TimeAligner::nextHoldExpiry() const {
  if (pending_.empty()) return std::nullopt;
  const auto hold = toDuration(options_.imu_hold_s);
  const WallClock::time_point arrival = pending_.begin()->second.arrival;
  if (imuKeepsUp()) return arrival + hold;
  const WallClock::time_point last_imu = last_imu_arrival_ ? *last_imu_arrival_ : *first_seen_;
  return std::min(arrival, last_imu) + hold;
}

void TimeAligner::rememberReleased(GnssSource source, GpsNanos t) {
  recent_.emplace_back(source, t);
  if (recent_.size() > kRememberedEpochs) recent_.pop_front();
}

bool TimeAligner::recentlyReleased(GnssSource source, GpsNanos t) const {
  return std::find(recent_.begin(), recent_.end(), std::make_pair(source, t)) != recent_.end();
}

void TimeAligner::noteReplayed(const AlignedSample& sample) {
  if (const auto* imu = std::get_if<SequencedImu>(&sample)) {
    const GpsNanos t = imu->sample.time;
    last_released_imu_ = t;
    if (!processed_until_ || t > *processed_until_) processed_until_ = t;
    noteImuTime(t);
    noteDataTime(t);
    return;
  }
  if (const auto* odometry = std::get_if<SequencedOdometry>(&sample)) {
    const GpsNanos t = odometry->sample.time;
    last_released_odometry_ = t;
    if (!processed_until_ || t > *processed_until_) processed_until_ = t;
    noteOdometryTime(t);
    noteDataTime(t);
    return;
  }
  const GnssEpoch& epoch = std::get<GnssEpoch>(sample);
  const GpsNanos t = epoch.time();
  if (!processed_until_ || t > *processed_until_) processed_until_ = t;
  if (!newest_released_epoch_ || t > *newest_released_epoch_) newest_released_epoch_ = t;
  rememberReleased(epoch.source(), t);
  noteDataTime(t);
}

void TimeAligner::reset() {
  imu_.clear();
  processed_until_.reset();
  last_released_imu_.reset();
  newest_imu_.reset();
  imu_interval_ = 0;
  newest_released_epoch_.reset();
  odometry_.clear();
  last_released_odometry_.reset();
  newest_odometry_.reset();
  first_seen_.reset();
  last_imu_arrival_.reset();
  pending_.clear();
  recent_.clear();
  newest_data_.reset();
  ahead_in_a_row_ = 0;
}

}  // namespace canyon
