#pragma once
// Alignment of the strapdown INS before its first state (docs/models.md, "Alignment").
//  1. Standstill: while the last second of IMU is at rest (ins::alignStatic) and its mean force
//     stays where the standstill's first second had it, roll and pitch come from gravity and the
//     gyro's mean rate is the bias plus the Earth's rotation. A smooth straight start passes the
//     spread tests but moves the mean force (its acceleration): that ends the standstill.
//  2. Start of motion: the gyro, less that mean rate, carries the level attitude forward (its
//     heading is still unknown, so it is carried in a frame of arbitrary heading).
//  3. Heading: once the GNSS positions of the last few seconds have moved far enough (well beyond
//     their noise) at a walking pace or more, the heading of the body x axis is that of the GNSS
//     track (a car drives forward, a phone is held forward), less the turn the gyro saw meanwhile.
// Without a standstill before the motion, roll and pitch start level and the gyro bias zero, each
// with a wide sigma. Everything is in the IMU's body frame (x forward, y left, z up).
#include <deque>
#include <optional>
#include <string>

#include "solver/core/alignment_options.h"
#include "solver/ins/static_alignment.h"
#include "solver/measurements.h"

namespace canyon {

// The first strapdown state the alignment gives, at the GNSS epoch that completed it.
struct AlignedStart {
  Mat3 attitude = Mat3::Identity();  // R_EB, body -> ECEF
  Vec3 gyro_bias = Vec3::Zero();     // rad/s, body frame
  Vec3 velocity = Vec3::Zero();      // ECEF, m/s: the GNSS track's mean over the baseline
  Vec3 attitude_sigmas = Vec3::Zero();  // rad, on the body-frame tangent (roll, pitch, heading when level)
  Vec3 gyro_bias_sigmas = Vec3::Zero(); // rad/s
  bool from_standstill = false;
};

class StrapdownAlignment {
 public:
  explicit StrapdownAlignment(const StrapdownAlignmentOptions& options = {}) : options_(options) {}

  // Samples in time order (the estimator has checked them).
  void addImu(const ImuSample& sample);
  // The antenna's GNSS position (ECEF) at an epoch and its horizontal 1-sigma, m. Returns the
  // first state once the heading is known; nullopt while waiting. waitingFor() names what it waits
  // for, a phrase that reads after "waiting for" ("the first IMU sample").
  std::optional<AlignedStart> addPosition(GpsNanos time, const Vec3& position, double sigma);
  const std::string& waitingFor() const { return waiting_for_; }

 private:
  struct TrackPoint {
    GpsNanos time;
    Vec3 position;
    double sigma;
    double carried_heading;  // heading of the carried attitude at this time, rad
  };
  void detectStandstill();

  StrapdownAlignmentOptions options_;
  std::deque<ImuSample> recent_;           // the last standstill_s of IMU
  std::optional<ins::StaticAlignment> rest_;  // the newest standstill (heading 0)
  Vec3 rest_rate_ = Vec3::Zero();          // the gyro's mean rate at rest: bias + Earth rate
  Mat3 carried_ = Mat3::Identity();        // body -> local level frame of arbitrary heading
  std::optional<Vec3> last_position_;      // for the standstill's gravity check
  Vec3 rest_position_ = Vec3::Zero();
  bool at_rest_ = false;                   // the last IMU window was a standstill
  bool may_start_rest_ = true;             // false from a standstill's smooth end until visible motion
  Vec3 rest_force_ = Vec3::Zero();         // the mean force of the standstill's first second
  std::deque<TrackPoint> track_;
  std::string waiting_for_ = "the first GNSS position";
};

}  // namespace canyon
