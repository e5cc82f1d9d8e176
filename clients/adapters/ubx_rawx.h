#pragma once
// UBX-RXM-RAWX (class 0x02, id 0x15): the receiver's raw measurements of one epoch. Payload: a
// 16-byte header (rcvTow R8, week U2, leapS I1, numMeas U1, recStat X1, version U1, 2 reserved)
// and numMeas blocks of 32 bytes (prMes R8, cpMes R8, doMes R4, gnssId, svId, sigId, freqId,
// locktime U2, cno, prStdev, cpStdev, doStdev, trkStat, reserved).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "solver/or_refusal.h"
#include "solver/time.h"

namespace canyon {

constexpr std::uint8_t kUbxClassRxm = 0x02;
constexpr std::uint8_t kUbxIdRawx = 0x15;

struct RawxMeasurement {
  double pseudorange_m = 0;
  double carrier_phase_cycles = 0;
  double doppler_hz = 0;
  std::uint8_t gnss_id = 0, sv_id = 0, sig_id = 0, freq_id = 0;
  std::uint16_t lock_time_ms = 0;
  double cn0_dbhz = 0;
  double pseudorange_sigma_m = 0;  // 0.01 * 2^prStdev
  std::uint8_t tracking_status = 0;
  bool pseudorangeValid() const { return tracking_status & 0x01; }
  bool carrierPhaseValid() const { return tracking_status & 0x02; }
};

struct RawxEpoch {
  double receiver_tow_s = 0;  // receiver time of week (includes the receiver clock offset)
  int week = 0;               // GPS week
  int leap_seconds = 0;       // GPS - UTC, s
  bool leap_seconds_valid = false;
  bool clock_reset = false;
  int version = 0;
  std::vector<RawxMeasurement> measurements;
  GpsNanos time() const;      // week and receiver_tow_s as GPS time
};

// Parses a RAWX payload; refused when its length disagrees with numMeas or a value is
// out of range (rcvTow outside [0, 604800), non-finite pseudorange).
OrRefusal<RawxEpoch> parseRawx(const std::vector<std::uint8_t>& payload);

}  // namespace canyon
