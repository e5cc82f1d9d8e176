// Fuzz target: the checks that every sample crossing the DDS wire passes before canyon uses it:
// the server's input conversions (IMU, pseudorange epoch, position fix, odometry: fromWire) and the
// recorder's output rows (estimate, final state, residuals, status). The first byte picks the
// type; the rest fills every field. Values are what the DDS deserialiser can deliver: any number,
// strings terminated within their bound, booleans 0 or 1, sequences up to twice their bound.
// A check may accept or refuse (refusals throw std::invalid_argument in the row builders); a
// crash or a sanitizer report is a bug.
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "clients/record/wire_rows.h"
#include "fuzz_bytes.h"
#include "idl/conversions/measurements.h"
#include "idl/conversions/window.h"

namespace {

using canyon::fuzz::FuzzBytes;

template <std::size_t N>
void numbers(FuzzBytes& in, double (&out)[N], double scale) {
  for (double& v : out) v = in.number(scale);
}

// A sequence's elements live in `storage`, which outlives the sample's use.
template <class Seq, class Element, class Fill>
void sequence(FuzzBytes& in, Seq& seq, std::vector<Element>& storage, std::uint32_t bound, Fill fill) {
  storage.assign(in.byte() % (2 * bound + 1), Element{});
  for (Element& e : storage) fill(e);
  seq._maximum = seq._length = static_cast<std::uint32_t>(storage.size());
  seq._buffer = storage.empty() ? nullptr : storage.data();
  seq._release = false;
}

// The strapdown INS's members that Estimate and WindowState both append.
template <class Sample>
void attitude(FuzzBytes& in, Sample& s) {
  s.has_attitude = in.flag();
  numbers(in, s.attitude_wxyz, 1);
  numbers(in, s.roll_pitch_yaw_rad, 4);
  numbers(in, s.attitude_variance, 0.01);
  numbers(in, s.gyro_bias, 0.01);
  numbers(in, s.gyro_bias_variance, 1e-4);
}

void imu(FuzzBytes& in) {
  canyon_v1_ImuSample s{};
  in.text(s.vehicle_id);
  s.time_ns = in.raw<std::int64_t>();
  s.seq = in.raw<std::uint64_t>();
  numbers(in, s.specific_force, 10);
  numbers(in, s.angular_rate, 1);
  s.has_orientation = in.flag();
  numbers(in, s.orientation_wxyz, 1);
  s.has_specific_force_covariance = in.flag();
  numbers(in, s.specific_force_covariance, 0.01);
  s.has_angular_rate_covariance = in.flag();
  numbers(in, s.angular_rate_covariance, 0.001);
  s.has_orientation_covariance = in.flag();
  numbers(in, s.orientation_covariance, 0.01);
  canyon::fromWire(s);
}

void pseudoranges(FuzzBytes& in) {
  canyon_v1_PseudorangeEpoch s{};
  std::vector<canyon_v1_SatelliteObservation> storage;
  in.text(s.vehicle_id);
  s.time_ns = in.raw<std::int64_t>();
  s.seq = in.raw<std::uint64_t>();
  sequence(in, s.observations, storage, 64, [&](canyon_v1_SatelliteObservation& o) {
    o.system = in.byte();
    o.prn = in.byte();
    o.pseudorange_m = in.number(4e5);
    numbers(in, o.sat_position, 4e5);
    numbers(in, o.sat_velocity, 100);
    o.satellite_clock_m = in.number(1e3);
    o.iono_m = in.number(1);
    o.tropo_m = in.number(1);
    o.elevation_rad = in.number(0.1);
    o.azimuth_rad = in.number(0.1);
    o.cn0_dbhz = in.number(1);
    o.doppler_hz = in.number(100);
  });
  canyon::fromWire(s);
}

void fix(FuzzBytes& in) {
  canyon_v1_PositionFix s{};
  in.text(s.vehicle_id);
  s.time_ns = in.raw<std::int64_t>();
  s.seq = in.raw<std::uint64_t>();
  numbers(in, s.position, 1e5);
  s.has_covariance = in.flag();
  numbers(in, s.covariance_upper, 1);
  s.hdop = in.number(0.1);
  s.num_satellites = in.raw<std::int32_t>();
  canyon::fromWire(s);
}

void odometry(FuzzBytes& in) {
  canyon_v1_OdometrySample s{};
  in.text(s.vehicle_id);
  s.time_ns = in.raw<std::int64_t>();
  s.seq = in.raw<std::uint64_t>();
  s.speed_mps = in.number(10);
  s.yaw_rate_rps = in.number(0.1);
  s.speed_variance = in.number(0.01);
  s.yaw_rate_variance = in.number(0.001);
  s.has_body_velocity = in.flag();
  numbers(in, s.body_velocity, 10);
  canyon::fromWire(s);
}

void estimate(FuzzBytes& in) {
  canyon_v1_Estimate s{};
  in.text(s.vehicle_id);
  s.estimator = in.byte();
  s.time_ns = in.raw<std::int64_t>();
  s.seq = in.raw<std::uint64_t>();
  s.kind = in.byte();
  s.window_s = in.number(1);
  s.batch = in.flag();
  numbers(in, s.position, 1e5);
  numbers(in, s.velocity, 1);
  s.latitude_deg = in.number(1);
  s.longitude_deg = in.number(1);
  s.height_m = in.number(1);
  numbers(in, s.accel_bias, 0.01);
  s.clock_mask = in.byte();
  numbers(in, s.clock_bias_m, 1e3);
  s.has_clock_drift = in.flag();
  s.clock_drift_mps = in.number(1);
  numbers(in, s.position_covariance, 1);
  attitude(in, s);
  s.adaptive_window = in.flag();
  s.degraded = in.flag();
  s.degraded_reasons = in.raw<std::uint32_t>();
  canyon::estimateRow(s);
}

void finalState(FuzzBytes& in) {
  canyon_v1_FinalState s{};
  in.text(s.vehicle_id);
  s.estimator = in.byte();
  s.time_ns = in.raw<std::int64_t>();
  s.seq = in.raw<std::uint64_t>();
  s.state.time_ns = in.raw<std::int64_t>();
  numbers(in, s.state.position, 1e5);
  numbers(in, s.state.velocity, 1);
  numbers(in, s.state.accel_bias, 0.01);
  s.state.clock_mask = in.byte();
  numbers(in, s.state.clock_bias_m, 1e3);
  s.state.clock_drift_mps = in.number(1);
  numbers(in, s.state.position_variance, 1);
  numbers(in, s.state.velocity_variance, 1);
  numbers(in, s.state.clock_variance, 1);
  attitude(in, s.state);
  const double window_s = in.number(1);
  canyon::finalStateRow(s, canyon::wire::windowFromWire(in.flag(), window_s));
}

void residuals(FuzzBytes& in) {
  canyon_v1_Residuals s{};
  std::vector<canyon_v1_SatelliteResidual> storage;
  in.text(s.vehicle_id);
  s.estimator = in.byte();
  s.time_ns = in.raw<std::int64_t>();
  s.seq = in.raw<std::uint64_t>();
  sequence(in, s.satellites, storage, 64, [&](canyon_v1_SatelliteResidual& r) {
    r.system = in.byte();
    r.prn = in.byte();
    r.residual_m = in.number(1);
    r.sigma_m = in.number(1);
  });
  s.has_position_residual = in.flag();
  numbers(in, s.position_residual_enu, 1);
  numbers(in, s.position_sigma_enu, 1);
  s.lc_norm_m = in.number(1);
  s.tc_mean_m = in.number(1);
  canyon::Geodetic frame;
  frame.latitude = in.number(0.01);
  frame.longitude = in.number(0.01);
  frame.height = in.number(1);
  canyon::needsFrame(s);
  canyon::residualRows(s, frame);
}

void status(FuzzBytes& in) {
  canyon_v1_Status s{};
  std::vector<canyon_v1_EstimatorStatus> storage;
  in.text(s.vehicle_id);
  in.text(s.server_id);
  s.time_ns = in.raw<std::int64_t>();
  s.seq = in.raw<std::uint64_t>();
  s.uptime_s = in.number(1);
  s.memory_bytes = in.raw<std::uint64_t>();
  sequence(in, s.estimators, storage, 4, [&](canyon_v1_EstimatorStatus& e) {
    e.estimator = in.byte();
    e.enabled = in.flag();
    e.window_s = in.number(1);
    e.batch = in.flag();
    e.states = in.raw<std::uint32_t>();
    e.factors = in.raw<std::uint32_t>();
    e.updates = in.raw<std::uint64_t>();
    e.latency_p50_us = in.number(10);
    e.latency_p99_us = in.number(10);
  });
  for (canyon_v1_TopicCounts* c : {&s.imu, &s.pseudorange_epoch, &s.position_fix, &s.odometry})
    *c = {in.raw<std::uint64_t>(), in.raw<std::uint64_t>(), in.raw<std::uint64_t>()};
  canyon::statusRows(s);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzBytes in(data, size);
  try {
    switch (in.byte() % 8) {
      case 0: imu(in); break;
      case 1: pseudoranges(in); break;
      case 2: fix(in); break;
      case 3: estimate(in); break;
      case 4: finalState(in); break;
      case 5: residuals(in); break;
      case 6: status(in); break;
      case 7: odometry(in); break;
    }
  } catch (const std::invalid_argument&) {
    // a refused output sample (the recorder counts and reports it)
  }
  return 0;
}
