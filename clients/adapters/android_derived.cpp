#include "clients/adapters/android_derived.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <string_view>
#include <unordered_map>

#include "solver/geodesy.h"
#include "solver/gnss/gnss_ephemeris_time.h"
#include "solver/log/csv_row.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180.0;

// ---- CSV access -------------------------------------------------------------------------------

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

class Header {
 public:
  explicit Header(std::string_view line) {
    if (line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);  // UTF-8 byte order mark
    std::vector<std::string> names;
    if (splitCsvRow(trim(line), names)) names.clear();  // not a CSV row: no column is found
    for (size_t i = 0; i < names.size(); ++i) columns_.emplace(std::string(trim(names[i])), static_cast<int>(i));
    size_ = static_cast<int>(names.size());
  }
  bool has(const std::string& name) const { return columns_.count(name) > 0; }
  int at(const std::string& name) const { return columns_.at(name); }
  int size() const { return size_; }
  std::vector<std::string> missing(const std::vector<std::string>& required) const {
    std::vector<std::string> out;
    for (const auto& r : required) {
      if (!has(r)) out.push_back(r);
    }
    return out;
  }

 private:
  std::unordered_map<std::string, int> columns_;
  int size_ = 0;
};

// One data line; accessors report the first problem in `error` and return false.
class Row {
 public:
  Row(const Header& header, std::vector<std::string_view> fields) : header_(header), fields_(std::move(fields)) {}

  bool has(const std::string& column) const { return header_.has(column); }
  std::string_view text(const std::string& column) const { return trim(fields_[header_.at(column)]); }
  bool empty(const std::string& column) const { return text(column).empty(); }

  bool number(const std::string& column, double& out) {
    const std::string_view s = text(column);
    if (s.empty()) return failWith(fmt::format("{} is empty", column));
    const char* end = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(s.data(), end, out);
    if (ec != std::errc() || ptr != end) return failWith(fmt::format("{} '{}' is not a number", column, s));
    if (!std::isfinite(out)) return failWith(fmt::format("{} '{}' is not finite", column, s));
    return true;
  }
  bool integer(const std::string& column, std::int64_t& out) {
    const std::string_view s = text(column);
    if (s.empty()) return failWith(fmt::format("{} is empty", column));
    const char* end = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(s.data(), end, out);
    if (ec != std::errc() || ptr != end) return failWith(fmt::format("{} '{}' is not an integer", column, s));
    return true;
  }
  bool failWith(std::string reason) {
    error = std::move(reason);
    return false;
  }
  std::string error;

 private:
  const Header& header_;
  std::vector<std::string_view> fields_;
};

// Walks the data lines of a CSV file after its header, keeping the summary's books.
class CsvReader {
 public:
  CsvReader(std::string path, AndroidReadSummary& summary, int max_problems)
      : path_(std::move(path)), summary_(summary), max_problems_(max_problems) {}

  // Opens the file and reads the header; refused when it cannot.
  std::optional<Refusal> open() {
    in_.open(path_);
    if (!in_) return refusal("cannot open the file");
    std::string line;
    if (!std::getline(in_, line)) return refusal("the file is empty (no header line)");
    line_number_ = 1;
    header_.emplace(line);
    return std::nullopt;
  }
  const Header& header() const { return *header_; }

  // Next data line with the header's number of fields; malformed ones are reported and passed over.
  std::optional<Row> next() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_number_;
      if (trim(line).empty()) continue;
      ++summary_.data_lines;
      if (const auto why = splitCsvRow(trim(line), cells_)) {
        problem(*why);
        continue;
      }
      if (static_cast<int>(cells_.size()) != header_->size()) {
        problem(fmt::format("{} fields where the header has {}", cells_.size(), header_->size()));
        continue;
      }
      return Row(*header_, std::vector<std::string_view>(cells_.begin(), cells_.end()));
    }
    return std::nullopt;
  }

  void problem(const std::string& reason) {
    ++summary_.malformed_lines;
    ++summary_.skipped["malformed line"];
    if (static_cast<int>(summary_.problems.size()) < max_problems_) {
      summary_.problems.push_back(fmt::format("{}:{}: {}", path_, line_number_, reason));
    }
  }
  void skip(const std::string& reason) { ++summary_.skipped[reason]; }
  int lineNumber() const { return line_number_; }

 private:
  Refusal refusal(const char* reason) const { return Refusal{RefusalCode::InvalidValue, fmt::format("{}: {}", path_, reason)}; }
  std::string path_;
  AndroidReadSummary& summary_;
  int max_problems_;
  std::ifstream in_;
  std::optional<Header> header_;
  std::vector<std::string> cells_;  // backing store of the current row's fields
  int line_number_ = 0;
};

// ---- GNSS measurements ------------------------------------------------------------------------

// Android GnssStatus constellation codes.
std::optional<GnssSystem> systemFromAndroid(std::int64_t code, std::string* unsupported_name) {
  switch (code) {
    case 1: return GnssSystem::GPS;
    case 3: return GnssSystem::GLONASS;
    case 5: return GnssSystem::BeiDou;
    case 6: return GnssSystem::Galileo;
    case 2: *unsupported_name = "SBAS"; return std::nullopt;
    case 4: *unsupported_name = "QZSS"; return std::nullopt;
    case 7: *unsupported_name = "IRNSS"; return std::nullopt;
    default: *unsupported_name = fmt::format("code {}", code); return std::nullopt;
  }
}

// GPS_L5, GAL_E5A, BDS_B2A, QZS_J5 (and their 2023 suffixed spellings) are the lower band.
AndroidBand bandOf(std::string_view signal_type) {
  for (const char* tag : {"L5", "E5", "B2", "J5"}) {
    if (signal_type.find(tag) != std::string_view::npos) return AndroidBand::L5;
  }
  return AndroidBand::L1;
}

struct Format {
  const char* name;
  std::string time, constellation, svid, signal, raw_pr, sat_clock, isrb, iono, tropo;
  std::array<std::string, 3> position, velocity;
  std::string received_sv_time;
  // Optional in the format (empty when the format has none).
  std::string elevation_deg, azimuth_deg, cn0, pseudorange_rate, carrier_frequency, message_type;
  bool time_is_unix = false;
};

const Format kDerived2021{"GSDC 2021 derived",
                          "millisSinceGpsEpoch", "constellationType", "svid", "signalType", "rawPrM",
                          "satClkBiasM", "isrbM", "ionoDelayM", "tropoDelayM",
                          {"xSatPosM", "ySatPosM", "zSatPosM"}, {"xSatVelMps", "ySatVelMps", "zSatVelMps"},
                          "receivedSvTimeInGpsNanos", "", "", "", "", "", "", false};
const Format kDeviceGnss{"GSDC device_gnss",
                         "utcTimeMillis", "ConstellationType", "Svid", "SignalType", "RawPseudorangeMeters",
                         "SvClockBiasMeters", "IsrbMeters", "IonosphericDelayMeters", "TroposphericDelayMeters",
                         {"SvPositionXEcefMeters", "SvPositionYEcefMeters", "SvPositionZEcefMeters"},
                         {"SvVelocityXEcefMetersPerSecond", "SvVelocityYEcefMetersPerSecond",
                          "SvVelocityZEcefMetersPerSecond"},
                         "ReceivedSvTimeNanosSinceGpsEpoch", "SvElevationDegrees", "SvAzimuthDegrees", "Cn0DbHz",
                         "PseudorangeRateMetersPerSecond", "CarrierFrequencyHz", "MessageType", true};

std::vector<std::string> requiredColumns(const Format& f) {
  std::vector<std::string> out = {f.time, f.constellation, f.svid, f.signal, f.raw_pr, f.sat_clock,
                                  f.isrb, f.iono, f.tropo, f.received_sv_time};
  out.insert(out.end(), f.position.begin(), f.position.end());
  out.insert(out.end(), f.velocity.begin(), f.velocity.end());
  return out;
}

struct Candidate {
  SatelliteObservation obs;
  AndroidBand band;
};

// Parses one measurement line; nullopt with the row's error set, or with `skip_reason` set when
// the line is valid but not usable.
std::optional<std::pair<GpsNanos, Candidate>> parseMeasurement(Row& row, const Format& f,
                                                               const AndroidDerivedOptions& options,
                                                               std::string& skip_reason) {
  if (!f.message_type.empty() && row.has(f.message_type) && row.text(f.message_type) != "Raw") {
    skip_reason = "not a Raw record";
    return std::nullopt;
  }
  std::int64_t code = 0, svid = 0, stamp_ms = 0;
  if (!row.integer(f.constellation, code) || !row.integer(f.svid, svid) || !row.integer(f.time, stamp_ms)) {
    return std::nullopt;
  }
  std::string unsupported;
  const auto system = systemFromAndroid(code, &unsupported);
  if (!system) {
    skip_reason = "constellation not estimated: " + unsupported;
    return std::nullopt;
  }
  if (row.empty(f.position[0])) {
    skip_reason = "no satellite position (no ephemeris)";
    return std::nullopt;
  }

  GpsNanos time = 0;
  if (f.time_is_unix) {
    const auto gps = gpsTimeFromUnixMillis(stamp_ms);
    if (!gps) {
      row.failWith(fmt::format("{} {} is before the GPS epoch", f.time, stamp_ms));
      return std::nullopt;
    }
    time = *gps;
  } else {
    time = stamp_ms * 1'000'000 - options.derived_2021_time_shift;
  }

  Candidate c;
  c.obs.system = *system;
  c.obs.prn = static_cast<int>(svid);
  c.band = bandOf(row.text(f.signal));
  double raw_pr = 0, isrb = 0, received_sv_time = 0;
  if (!row.number(f.raw_pr, raw_pr) || !row.number(f.isrb, isrb) || !row.number(f.sat_clock, c.obs.satellite_clock) ||
      !row.number(f.iono, c.obs.iono) || !row.number(f.tropo, c.obs.tropo) ||
      !row.number(f.received_sv_time, received_sv_time)) {
    return std::nullopt;
  }
  for (int k = 0; k < 3; ++k) {
    if (!row.number(f.position[k], c.obs.sat_position[k]) || !row.number(f.velocity[k], c.obs.sat_velocity[k])) {
      return std::nullopt;
    }
  }
  if (!(raw_pr > 0)) {
    row.failWith(fmt::format("{} {} is not positive", f.raw_pr, raw_pr));
    return std::nullopt;
  }
  c.obs.pseudorange = raw_pr - isrb;  // ISRB is a receiver-side bias: see the header comment

  const double travel_time = (static_cast<double>(time) - received_sv_time) * 1e-9;
  if (!(travel_time > 0 && travel_time <= options.max_travel_time_s)) {
    skip_reason = "implausible signal travel time";
    return std::nullopt;
  }

  if (!f.elevation_deg.empty() && row.has(f.elevation_deg) && !row.empty(f.elevation_deg)) {
    double el = 0, az = 0;
    if (!row.number(f.elevation_deg, el) || !row.number(f.azimuth_deg, az)) return std::nullopt;
    if (std::abs(el) > 90) {
      row.failWith(fmt::format("{} {} is outside [-90, 90]", f.elevation_deg, el));
      return std::nullopt;
    }
    c.obs.elevation = el * kDeg;
    c.obs.azimuth = az * kDeg;
  }
  if (!f.cn0.empty() && row.has(f.cn0) && !row.empty(f.cn0)) {
    if (!row.number(f.cn0, c.obs.cn0)) return std::nullopt;
    if (c.obs.cn0 < 0) {
      row.failWith(fmt::format("{} {} is negative", f.cn0, c.obs.cn0));
      return std::nullopt;
    }
  }
  if (!f.pseudorange_rate.empty() && row.has(f.pseudorange_rate) && row.has(f.carrier_frequency) &&
      !row.empty(f.pseudorange_rate) && !row.empty(f.carrier_frequency)) {
    double rate = 0, frequency = 0;
    if (!row.number(f.pseudorange_rate, rate) || !row.number(f.carrier_frequency, frequency)) return std::nullopt;
    c.obs.doppler = -rate * frequency / kSpeedOfLight;  // a closing range (negative rate) raises the frequency
  }
  return std::make_pair(time, c);
}

// One observation per satellite: the first signal on the preferred band, else the first on the other.
std::vector<SatelliteObservation> onePerSatellite(const std::vector<Candidate>& candidates, AndroidBand preferred,
                                                  CsvReader& books) {
  std::set<std::pair<int, int>> has_preferred;
  for (const auto& c : candidates) {
    if (c.band == preferred) has_preferred.insert({index(c.obs.system), c.obs.prn});
  }
  std::vector<SatelliteObservation> out;
  std::set<std::pair<int, int>> taken;
  for (const auto& c : candidates) {
    const std::pair<int, int> key{index(c.obs.system), c.obs.prn};
    if (has_preferred.count(key) && c.band != preferred) {
      books.skip("other band of a satellite already used");
    } else if (!taken.insert(key).second) {
      books.skip("repeated signal of a satellite already used");
    } else {
      out.push_back(c.obs);
    }
  }
  return out;
}

// ---- ground truth -----------------------------------------------------------------------------

struct TruthFormat {
  std::string time, latitude, longitude, height, speed, course;
  bool time_is_unix;
};
const TruthFormat kTruth2021{"millisSinceGpsEpoch", "latDeg", "lngDeg", "heightAboveWgs84EllipsoidM",
                             "speedMps", "courseDegree", false};
const TruthFormat kTruth2022{"UnixTimeMillis", "LatitudeDegrees", "LongitudeDegrees", "AltitudeMeters",
                             "SpeedMps", "BearingDegrees", true};

}  // namespace

OrRefusal<AndroidGnssData> readAndroidGnss(const std::string& path, const AndroidDerivedOptions& options) {
  if (!(options.max_travel_time_s > 0))
    return Refusal{RefusalCode::InvalidValue,
                   fmt::format("{}: max_travel_time_s {} must be positive", path, options.max_travel_time_s)};
  AndroidGnssData data;
  CsvReader reader(path, data.summary, options.max_problem_messages);
  if (auto refused = reader.open()) return std::move(*refused);

  const Header& header = reader.header();
  const Format* format = nullptr;
  if (header.has("millisSinceGpsEpoch") && header.has("rawPrM")) format = &kDerived2021;
  if (header.has("utcTimeMillis") && header.has("RawPseudorangeMeters")) format = &kDeviceGnss;
  if (!format)
    return Refusal{RefusalCode::InvalidValue,
                   fmt::format("{}:1: header is neither a GSDC 2021 _derived.csv (millisSinceGpsEpoch, rawPrM, ...) "
                               "nor a device_gnss.csv (utcTimeMillis, RawPseudorangeMeters, ...)", path)};
  const auto missing = header.missing(requiredColumns(*format));
  if (!missing.empty())
    return Refusal{RefusalCode::InvalidValue,
                   fmt::format("{}:1: {} header lacks column(s) {}", path, format->name, fmt::join(missing, ", "))};

  std::map<GpsNanos, std::vector<Candidate>> by_time;
  while (auto row = reader.next()) {
    std::string skip_reason;
    auto parsed = parseMeasurement(*row, *format, options, skip_reason);
    if (parsed) {
      by_time[parsed->first].push_back(parsed->second);
    } else if (!skip_reason.empty()) {
      reader.skip(skip_reason);
    } else {
      reader.problem(row->error);
    }
  }
  for (const auto& [time, candidates] : by_time) {
    PseudorangeEpoch epoch;
    epoch.time = time;
    epoch.observations = onePerSatellite(candidates, options.preferred_band, reader);
    data.summary.observations += static_cast<int>(epoch.observations.size());
    data.epochs.push_back(std::move(epoch));
  }
  return data;
}

OrRefusal<AndroidGroundTruthData> readAndroidGroundTruth(const std::string& path,
                                                         const AndroidGroundTruthOptions& options) {
  AndroidGroundTruthData data;
  CsvReader reader(path, data.summary, options.max_problem_messages);
  if (auto refused = reader.open()) return std::move(*refused);
  const Header& header = reader.header();
  const TruthFormat* format = nullptr;
  if (header.has(kTruth2021.time) && header.has(kTruth2021.latitude)) format = &kTruth2021;
  if (header.has(kTruth2022.time) && header.has(kTruth2022.latitude)) format = &kTruth2022;
  if (!format)
    return Refusal{RefusalCode::InvalidValue,
                   fmt::format("{}:1: header is neither a GSDC 2021 ground truth (millisSinceGpsEpoch, latDeg, ...) "
                               "nor a 2022+ one (UnixTimeMillis, LatitudeDegrees, ...)", path)};
  const auto missing = header.missing({format->time, format->latitude, format->longitude, format->height});
  if (!missing.empty())
    return Refusal{RefusalCode::InvalidValue,
                   fmt::format("{}:1: ground-truth header lacks column(s) {}", path, fmt::join(missing, ", "))};
  const bool has_motion = header.has(format->speed) && header.has(format->course);

  while (auto row = reader.next()) {
    std::int64_t stamp_ms = 0;
    double lat = 0, lon = 0, height = 0;
    if (!row->integer(format->time, stamp_ms) || !row->number(format->latitude, lat) ||
        !row->number(format->longitude, lon) || !row->number(format->height, height)) {
      reader.problem(row->error);
      continue;
    }
    if (std::abs(lat) > 90 || std::abs(lon) > 180) {
      reader.problem(fmt::format("latitude {} / longitude {} deg out of range", lat, lon));
      continue;
    }
    GroundTruth truth;
    if (format->time_is_unix) {
      const auto gps = gpsTimeFromUnixMillis(stamp_ms);
      if (!gps) {
        reader.problem(fmt::format("{} {} is before the GPS epoch", format->time, stamp_ms));
        continue;
      }
      truth.time = *gps;
    } else {
      truth.time = stamp_ms * 1'000'000;
      height += options.height_offset_2021_m;
    }
    truth.position = geodeticToEcef({lat * kDeg, lon * kDeg, height});
    if (has_motion && !row->empty(format->speed) && !row->empty(format->course)) {
      double speed = 0, course = 0;
      if (!row->number(format->speed, speed) || !row->number(format->course, course)) {
        reader.problem(row->error);
        continue;
      }
      const Vec3 enu(speed * std::sin(course * kDeg), speed * std::cos(course * kDeg), 0.0);
      truth.velocity = enuToEcefRotation(lat * kDeg, lon * kDeg) * enu;
    }
    data.points.push_back(truth);
  }
  std::stable_sort(data.points.begin(), data.points.end(),
                   [](const GroundTruth& a, const GroundTruth& b) { return a.time < b.time; });
  data.summary.observations = static_cast<int>(data.points.size());
  return data;
}

}  // namespace canyon
