#include "tests/interop/solver_to_wire.h"

#include <stdexcept>
#include <string>

namespace canyon::interop {

namespace {

std::array<double, 3> array3(const Vec3& v) { return {v[0], v[1], v[2]}; }

template <class Wire>
void stamp(Wire& w, const std::string& vehicle_id, GpsNanos time, std::uint64_t seq) {
  w.vehicle_id(vehicle_id);
  w.time_ns(time);
  w.seq(seq);
}

}  // namespace

v1::ImuSample toFastDds(const ImuSample& imu, const std::string& vehicle_id, std::uint64_t seq) {
  v1::ImuSample w;
  stamp(w, vehicle_id, imu.time, seq);
  w.specific_force(array3(imu.specific_force));
  w.angular_rate(array3(imu.angular_rate));
  w.has_orientation(imu.orientation.has_value());
  if (imu.orientation) {
    const Eigen::Quaterniond& q = *imu.orientation;
    w.orientation_wxyz({q.w(), q.x(), q.y(), q.z()});
  }
  return w;
}

v1::PseudorangeEpoch toFastDds(const PseudorangeEpoch& epoch, const std::string& vehicle_id, std::uint64_t seq) {
  // fastddsgen's code writes a sequence of any length; Cyclone drops a sample over the bound
  // without a word, so refuse it here, as canyon's own toWire does.
  if (epoch.observations.size() > v1::MAX_SATELLITES)
    throw std::invalid_argument("PseudorangeEpoch with " + std::to_string(epoch.observations.size()) +
                                " observations: the wire carries at most " + std::to_string(v1::MAX_SATELLITES));
  v1::PseudorangeEpoch w;
  stamp(w, vehicle_id, epoch.time, seq);
  for (const SatelliteObservation& in : epoch.observations) {
    v1::SatelliteObservation& o = w.observations().emplace_back();
    o.system(static_cast<std::uint8_t>(in.system));  // the wire's SYSTEM_* follow GnssSystem
    o.prn(static_cast<std::uint8_t>(in.prn));
    o.pseudorange_m(in.pseudorange);
    o.sat_position(array3(in.sat_position));
    o.sat_velocity(array3(in.sat_velocity));
    o.satellite_clock_m(in.satellite_clock);
    o.iono_m(in.iono);
    o.tropo_m(in.tropo);
    o.elevation_rad(in.elevation);
    o.azimuth_rad(in.azimuth);
    o.cn0_dbhz(in.cn0);
    o.doppler_hz(in.doppler);
  }
  return w;
}

v1::PositionFix toFastDds(const PositionFix& fix, const std::string& vehicle_id, std::uint64_t seq) {
  v1::PositionFix w;
  stamp(w, vehicle_id, fix.time, seq);
  w.position(array3(fix.position));
  w.has_covariance(fix.covariance.has_value());
  if (fix.covariance) {
    const Mat3& c = *fix.covariance;
    w.covariance_upper({c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)});
  }
  w.hdop(fix.hdop);
  w.num_satellites(fix.num_satellites);
  return w;
}

}  // namespace canyon::interop
