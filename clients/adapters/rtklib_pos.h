#pragma once
// RTKLIB solution files (.pos) as ground truth. The column header is the last comment line
// ('%') that starts with the time system; recognised layouts:
//   time    "GPST" or "UTC", as "yyyy/mm/dd hh:mm:ss.sss" or as "week tow" (two fields either way)
//   position latitude(deg) longitude(deg) height(m) (ellipsoidal height, RTKLIB's default)
//            or x-ecef(m) y-ecef(m) z-ecef(m)
//   quality  Q (1 fix, 2 float, 3 SBAS, 4 DGPS, 5 single, 6 PPP): fixed = (Q == 1)
//   velocity vn(m/s) ve(m/s) vu(m/s) or vx-ecef(m/s) vy-ecef(m/s) vz-ecef(m/s), optional (zero
//            when absent)
// Latitude/longitude written in degrees-minutes-seconds and JST time are refused with the reason.
// Malformed lines (field count, number, invalid date, time not increasing) are skipped and
// reported as "file:line: reason".
#include <optional>
#include <string>
#include <vector>

#include "solver/measurements.h"
#include "solver/or_refusal.h"

namespace canyon {

struct RtklibPosOptions {
  // Added to every height before the conversion to ECEF, m. RTKLIB writes ellipsoidal heights by
  // default but can write heights above mean sea level under the same column name (and solutions
  // converted from NMEA GGA carry the GGA altitude): then pass minus the geoid separation. 0 by
  // default. Horizontal errors hardly change with it; the ECEF point does.
  double height_offset_m = 0;
  std::size_t max_problem_messages = 100;
};

struct RtklibPosSummary {
  int data_lines = 0;
  int points = 0;
  int fixed = 0;           // points with Q = 1
  int malformed_lines = 0;
  std::vector<std::string> problems;  // "file:line: reason"
  std::string time_system;            // "GPST" or "UTC"
  bool has_velocity = false;
};

struct RtklibPosData {
  std::vector<GroundTruth> points;  // strictly increasing time
  RtklibPosSummary summary;
};

// Refused (reason "file[:line]: reason") when the file cannot be read, has no column header, or
// the header lacks a position, a quality column or a supported time system.
OrRefusal<RtklibPosData> readRtklibPos(const std::string& path, const RtklibPosOptions& options = {});

}  // namespace canyon
