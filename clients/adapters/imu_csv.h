#pragma once
// Raw IMU CSV logs as recorded next to a u-blox stream by RTKLIB (rtklibexplorer GNSS_IMU data):
// one sample per line, "ax,ay,az,gx,gy,gz,counter" with acceleration in g, angular rate in deg/s
// and the sensor's millisecond counter. The counter is mapped to GPS time through the RTKLIB
// time-tag file written with the log (rtklib_tag.h):
//
//  1. Every complete line gets its arrival time: the tick of the first tag record whose file
//     position covers the line's end.
//  2. arrival = a + b * counter is fitted by least squares over those lines (b absorbs the
//     drift between the sensor's and the logger's clocks).
//  3. The line is shifted down by the smallest residual, so that no sample is stamped later than
//     it arrived: the lower envelope of the arrival times, which removes the mean transport and
//     buffering latency instead of keeping it.
// The logger's ticks move in steps of about 16 ms (Windows timer), so the mapping is good to
// about that much; docs/real-data.md gives the comparison with the upstream conversion.
//
// Tag positions count the bytes as they were written. A file whose CRLF line ends became LF on
// the way (a git checkout) is shorter than the tag says by one byte per line; the reader detects
// this from the sizes and counts the missing bytes back (ImuCsvOptions::line_ends).
//
// Samples carry no orientation (the sensor has no attitude output), so canyon's INS factor does
// not use them and the estimators fall back to the constant-velocity motion model. Malformed
// lines (wrong field count, not a number, counter not increasing) are skipped and reported as
// "file:line: reason"; the first line of such a log is usually cut (logging starts mid-line).
#include <optional>
#include <string>
#include <vector>

#include "clients/adapters/rtklib_tag.h"
#include "solver/measurements.h"
#include "solver/or_refusal.h"

namespace canyon {

enum class TagLineEnds {
  Auto,         // restore the CRLF bytes when that makes the file match the tag's last position
  AsRead,       // tag positions are positions in the file as it is
  RestoreCrlf,  // every LF was written as CRLF
};

struct ImuCsvOptions {
  double standard_gravity = 9.80665;  // m/s^2 per g (the accelerometer's unit)
  TagLineEnds line_ends = TagLineEnds::Auto;
  std::size_t max_problem_messages = 100;
};

// counter (ms) -> GPS time: start + offset_s + slope * (counter - counter_origin) / 1000.
struct ImuClockFit {
  std::int64_t counter_origin_ms = 0;
  double offset_s = 0;          // after the lower-envelope shift
  double slope = 1;             // GPST seconds per counter second
  double residual_rms_s = 0;    // of the least-squares fit to the arrival times
  double latency_shift_s = 0;   // how far the fit was moved down (the smallest residual, <= 0)
  double max_latency_s = 0;     // largest arrival time minus mapped time
  int lines_used = 0;           // lines with an arrival time
  GpsNanos start = 0;           // the tag's start
  GpsNanos timeOf(std::int64_t counter_ms) const;
};

struct ImuCsvSummary {
  int data_lines = 0;
  int samples = 0;
  int malformed_lines = 0;
  std::vector<std::string> problems;  // "file:line: reason", the first max_problem_messages
  bool crlf_restored = false;
  ImuClockFit clock;
};

struct ImuCsvData {
  std::vector<ImuSample> samples;  // strictly increasing time, no orientation
  ImuCsvSummary summary;
};

// Refused (the reason names the file) when the file cannot be read, the tag has no records, or
// fewer than two lines can be matched with a tag record.
OrRefusal<ImuCsvData> readImuCsv(const std::string& csv_path, const RtklibTimeTag& tag,
                                 const ImuCsvOptions& options = {});

}  // namespace canyon
