#pragma once
// Readers for the Google Smartphone Decimeter Challenge (GSDC) Android files: per-satellite
// pseudoranges with the corrections derived by the dataset (satellite position, velocity and
// clock, inter-signal range bias, iono, tropo), and the reference trajectory.
//
// Formats, recognised by their header line:
//   2021 "_derived.csv": millisSinceGpsEpoch, constellationType, svid, signalType, rawPrM,
//        satClkBiasM, isrbM, ionoDelayM, tropoDelayM, x/y/zSatPosM, x/y/zSatVelMps, ...
//   2022+ "device_gnss.csv": utcTimeMillis, ConstellationType, Svid, SignalType,
//        RawPseudorangeMeters, SvClockBiasMeters, IsrbMeters, Ionospheric/TroposphericDelayMeters,
//        SvPosition*EcefMeters, SvVelocity*EcefMetersPerSecond, SvElevation/AzimuthDegrees, Cn0DbHz
//   ground truth: 2021 (millisSinceGpsEpoch, latDeg, lngDeg, heightAboveWgs84EllipsoidM) or
//        2022+ (UnixTimeMillis, LatitudeDegrees, LongitudeDegrees, AltitudeMeters).
//
// The dataset defines the corrected pseudorange as rawPr + satClkBias - isrb - iono - tropo. The
// ISRB is a receiver-side bias of the signal relative to GPS L1, so it is removed from the
// measurement: SatelliteObservation::pseudorange = rawPr - isrb, and satellite_clock, iono and
// tropo carry the other three terms for the pseudorange model to apply.
//
// Malformed lines are skipped and reported as "file:line: reason"; a missing file or a header
// without a required column fails the whole read. Nothing here throws.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "solver/measurements.h"
#include "solver/or_refusal.h"

namespace canyon {

enum class AndroidBand { L1, L5 };  // L1: GPS L1, Galileo E1, GLONASS G1, BeiDou B1, QZSS J1

struct AndroidDerivedOptions {
  // GSDC 2021 derived timestamps are one 1 Hz epoch late relative to the raw log and the ground
  // truth (competition hosts' note, also applied by gnss_lib_py). On the fixtures the signals'
  // own reception time, receivedSvTimeInGpsNanos + rawPrM / c, sits 999.6 ms before the stamp.
  // Subtracted from millisSinceGpsEpoch; device_gnss.csv (2022+) is not shifted.
  GpsNanos derived_2021_time_shift = kNanosPerSecond;
  // Signals whose travel time (epoch time - received satellite time) is outside (0, this] are
  // dropped (the hosts' timing-outlier rule): the receiver had not resolved their transmit time.
  double max_travel_time_s = 0.3;
  // canyon carries one observation per satellite: when a satellite has signals on both bands the
  // preferred one is kept and the other counted as skipped.
  AndroidBand preferred_band = AndroidBand::L1;
  // At most this many "file:line: reason" messages are kept (all are counted).
  int max_problem_messages = 100;
};

// What a read did with every data line.
struct AndroidReadSummary {
  int data_lines = 0;
  int observations = 0;                 // observations / truth points produced
  std::map<std::string, int> skipped;   // reason -> number of lines skipped for it
  std::vector<std::string> problems;    // "file:line: reason" for malformed lines
  int malformed_lines = 0;
};

struct AndroidGnssData {
  std::vector<PseudorangeEpoch> epochs;  // ordered by time, observations in file order
  AndroidReadSummary summary;
};

// Reads a 2021 _derived.csv or a 2022+ device_gnss.csv into pseudorange epochs.
// Constellations canyon does not estimate (SBAS, QZSS, IRNSS, unknown) are skipped and counted.
OrRefusal<AndroidGnssData> readAndroidGnss(const std::string& path, const AndroidDerivedOptions& options);

struct AndroidGroundTruthOptions {
  // Added to the 2021 heightAboveWgs84EllipsoidM: the 2021 reference heights are 61 m too high
  // (competition hosts' note, applied by gnss_lib_py). On the Pixel4 fixture SPP heights are then
  // 12 m below the reference on average, 73 m below without it (spp_android_test.cpp).
  // 2022+ AltitudeMeters are used as they are.
  double height_offset_2021_m = -61.0;
  int max_problem_messages = 100;
};

struct AndroidGroundTruthData {
  std::vector<GroundTruth> points;  // ordered by time; velocity from speed and course (horizontal)
  AndroidReadSummary summary;
};

// Reads a 2021 _ground_truth.csv or a 2022+ ground_truth.csv; latitude, longitude and height go
// to ECEF through solver/geodesy.h.
OrRefusal<AndroidGroundTruthData> readAndroidGroundTruth(const std::string& path,
                                                         const AndroidGroundTruthOptions& options);

}  // namespace canyon
