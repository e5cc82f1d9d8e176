#pragma once
// TimeAligner: puts the IMU, odometry and GNSS samples of one vehicle, as they arrive over DDS
// (separate topics, no order between them, a few samples swapped now and then), into the order the
// estimators and the offline runner use: every IMU and odometry sample at or before t (in time
// order, IMU first at equal times), then the GNSS epoch at t.
//
//  - IMU samples wait in a small reorder buffer (reorder_window_s of data time) and leave it in
//    time order. A sample at or before what already left (or before an epoch already processed)
//    is refused as out of order; one with the time of a sample already held, as a duplicate.
//  - A GNSS epoch at t leaves when the vehicle's IMU has passed t (a sample newer than
//    t + reorder_window_s arrived: with the default 0.02 s, two samples at 100 Hz),
//    when it has waited imu_hold_s itself, or when the vehicle sends no IMU: none for imu_hold_s
//    of wall time and the IMU fell behind the epochs (its newest sample more than one IMU interval
//    or the reorder window older than the newest released epoch). An IMU that kept up and went
//    quiet is a pause of the whole stream, whose IMU may be taken just after the next epoch, so
//    that epoch waits its own hold. The IMU at or before t leaves just before it. An epoch older
//    than the IMU already processed leaves at once: the estimators treat it as late.
//  - Odometry samples are held and refused by the same rules as IMU samples. A vehicle that sends
//    odometry has an epoch wait for its odometry to pass t too (as for the IMU), so the epoch
//    gets the speed and yaw rate up to its time.
//  - The same (source, time) twice is refused as a duplicate.
//  - A sample stamped more than max_lead_s after the newest one of any topic is refused as from the
//    future, unless lead_confirmations of them came in a row (the stream's new time after a silence).
// Wall time is passed in, so behaviour is deterministic under test.
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string_view>
#include <variant>
#include <vector>

#include "server/gnss_epoch.h"
#include "server/server_options.h"
#include "solver/measurements.h"
#include "solver/refusal.h"

namespace canyon {

using WallClock = std::chrono::steady_clock;

struct SequencedImu {
  std::uint64_t seq = 0;
  ImuSample sample;
};

struct SequencedOdometry {
  std::uint64_t seq = 0;
  OdometrySample sample;
};

using AlignedSample = std::variant<SequencedImu, GnssEpoch, SequencedOdometry>;

class TimeAligner {
 public:
  explicit TimeAligner(AlignmentOptions options);

  // nullopt when accepted (held until it can be released), else why not.
  std::optional<Refusal> addImu(const SequencedImu& imu, WallClock::time_point now);
  std::optional<Refusal> addEpoch(GnssEpoch epoch, WallClock::time_point now);
  std::optional<Refusal> addOdometry(const SequencedOdometry& odometry, WallClock::time_point now);

  // Appends what may go to the estimators now, in processing order. `holds_may_expire`: the
  // caller has taken everything its readers had, so an epoch still waiting for IMU after
  // imu_hold_s is really waiting for nothing. `flush`: release everything (shutdown, reset).
  void release(WallClock::time_point now, bool holds_may_expire, bool flush, std::vector<AlignedSample>& out);

  // When the first waiting epoch's hold expires (nullopt when none waits), for the caller's wait.
  std::optional<WallClock::time_point> nextHoldExpiry() const;
  std::size_t pendingEpochs() const { return pending_.size(); }
  std::size_t bufferedImu() const { return imu_.size(); }
  std::size_t bufferedOdometry() const { return odometry_.size(); }
  // Forgets everything (buffers, clocks, what was released): a reset vehicle starts over.
  void reset();
  // A sample released before a restart (rebuilt from the journal): counts as released, so that
  // what comes after it is sorted, refused as late or as a duplicate as it would have been.
  void noteReplayed(const AlignedSample& sample);

 private:
  struct Pending {
    GnssEpoch epoch;
    WallClock::time_point arrival;
  };
  // Refuses a sample stamped more than max_lead_s after the newest data (see AlignmentOptions).
  std::optional<Refusal> fromTheFuture(std::string_view what, GpsNanos t);
  void noteDataTime(GpsNanos t);
  bool ready(const Pending& p, WallClock::time_point now, bool holds_may_expire) const;
  bool imuKeepsUp() const;  // the IMU reached the newest released epoch: it is coming, not gone
  void noteImuTime(GpsNanos t);  // an IMU sample at t arrived or was replayed: newest time, interval
  void noteOdometryTime(GpsNanos t);  // an odometry sample at t arrived or was replayed
  // Releases the held IMU and odometry at or before t, merged in time order.
  void releaseImuUpTo(GpsNanos t, std::vector<AlignedSample>& out);
  // Holds a sample of an IMU or odometry stream, or says why not (duplicate, too late).
  template <class Held>
  std::optional<Refusal> hold(const char* what, const Held& sample, const std::optional<GpsNanos>& last_released,
                              std::map<GpsNanos, Held>& held, WallClock::time_point now);
  void rememberReleased(GnssSource source, GpsNanos t);
  bool recentlyReleased(GnssSource source, GpsNanos t) const;

  AlignmentOptions options_;
  std::map<GpsNanos, SequencedImu> imu_;          // held IMU, by time
  std::optional<GpsNanos> processed_until_;       // IMU at or before this is done with
  std::optional<GpsNanos> last_released_imu_;
  std::optional<GpsNanos> newest_imu_;             // newest IMU time received
  GpsNanos imu_interval_ = 0;                      // between the two newest IMU times received
  std::optional<GpsNanos> newest_released_epoch_;
  std::map<GpsNanos, SequencedOdometry> odometry_; // held odometry, by time
  std::optional<GpsNanos> last_released_odometry_;
  std::optional<GpsNanos> newest_odometry_;
  std::optional<WallClock::time_point> first_seen_;
  std::optional<WallClock::time_point> last_imu_arrival_;
  std::multimap<GpsNanos, Pending> pending_;       // GNSS epochs by time (arrival order at ties)
  std::deque<std::pair<GnssSource, GpsNanos>> recent_;  // bounded memory of released epochs
  std::optional<GpsNanos> newest_data_;            // newest time accepted on any topic
  std::size_t ahead_in_a_row_ = 0;                 // samples refused as from the future since the last near one
};

}  // namespace canyon
