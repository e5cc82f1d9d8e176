#include "clients/adapters/rinex_navigation.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <utility>

#include "clients/adapters/rinex_fields.h"
#include "clients/adapters/rinex_header.h"
#include "solver/gnss/gnss_ephemeris_time.h"
#include "solver/log/line_source.h"

namespace canyon {
namespace {

constexpr std::size_t kMaxLineBytes = 1024;
constexpr int kKeplerOrbitLines = 7;  // broadcast orbit lines after the first of GPS, Galileo, BeiDou

struct RecordLines {
  int first_line = 0;
  std::vector<std::string> lines;  // the record's first line and its continuation lines
};

// The value at (line, slot) of a record: slot 0..3 of each line are the four 19-character
// fields starting at column 4 (the first line's slot 0 is the epoch).
class RecordFields {
 public:
  explicit RecordFields(const RecordLines& r) : r_(r) {}
  OrRefusal<double> get(int line, int slot, const char* name) const {
    if (line >= static_cast<int>(r_.lines.size()))
      return Refusal{RefusalCode::InvalidValue,
                     fmt::format("{}: the record ends after {} lines (cut short?)", name, r_.lines.size())};
    const OrRefusal<double> v = parseRinexNumber(rinexField(r_.lines[line], 4 + 19 * slot, 19));
    if (!v) return Refusal{RefusalCode::InvalidValue, fmt::format("{} (line {} of the record): {}", name, line + 1, v.reason())};
    return v;
  }
  // Spare or optional fields: the value, or `fallback` when blank or absent.
  double optional(int line, int slot, double fallback) const {
    if (line >= static_cast<int>(r_.lines.size())) return fallback;
    const OrRefusal<double> v = parseRinexNumber(rinexField(r_.lines[line], 4 + 19 * slot, 19));
    return v ? *v : fallback;
  }

 private:
  const RecordLines& r_;
};

// Issue of data, health and flag fields are whole numbers in a double field: a value outside
// [-1, 1e6] (far beyond every system's range) cannot be one and would not fit an int.
std::optional<Refusal> notWholeNumbers(std::initializer_list<std::pair<double, const char*>> fields) {
  for (const auto& [v, name] : fields)
    if (!(v >= -1 && v <= 1e6))
      return Refusal{RefusalCode::InvalidValue, fmt::format("{} {} is not a plausible whole number", name, v)};
  return std::nullopt;
}

class NavigationReader {
 public:
  NavigationReader(std::istream& in, std::string source) : lines_(in, kMaxLineBytes), source_(std::move(source)) {}

  RinexNavigation read() {
    if (!readHeader()) return std::move(out_);
    std::optional<RecordLines> record;
    while (true) {
      const auto status = lines_.next();
      if (status == LineSource::Status::End) break;
      if (status == LineSource::Status::TooLong) {
        error(lines_.lineNumber(), fmt::format("line longer than {} bytes: skipped", kMaxLineBytes));
        continue;
      }
      const std::string_view line = lines_.line();
      if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
      if (line[0] != ' ') {
        if (record) handleRecord(*record);
        record = RecordLines{lines_.lineNumber(), {std::string(line)}};
      } else if (record) {
        record->lines.emplace_back(line);
      } else {
        error(lines_.lineNumber(), "continuation line without a record before it: skipped");
      }
    }
    if (record) handleRecord(*record);
    if (lines_.readFailed()) error(lines_.lineNumber(), "reading the file failed");
    return std::move(out_);
  }

 private:
  bool readHeader() {
    const auto version =
        readRinexHeader(lines_, 'N', source_, &out_.issues, [this](std::string_view line, std::string_view label) {
          if (label == "IONOSPHERIC CORR") readIonosphere(line);
        });
    if (version) out_.version = version->version;
    return version.has_value();
  }

  void readIonosphere(std::string_view line) {
    const std::string_view kind = rinexField(line, 0, 4);
    if (kind != "GPSA" && kind != "GPSB" && kind != "BDSA" && kind != "BDSB") return;  // GAL: NeQuick, not used
    std::array<double, 4> v{};
    for (int i = 0; i < 4; ++i) {
      const OrRefusal<double> x = parseRinexNumber(rinexField(line, 5 + 12 * i, 12));
      if (!x) {
        error(lines_.lineNumber(),
              fmt::format("IONOSPHERIC CORR {} coefficient {}: {}; the line is not used", kind, i, x.reason()));
        return;
      }
      v[i] = *x;
    }
    const bool alpha = kind[3] == 'A';
    auto& partial = kind[0] == 'G' ? gps_ : beidou_;
    (alpha ? partial.alpha : partial.beta) = v;
    (alpha ? partial.has_alpha : partial.has_beta) = true;
    if (partial.has_alpha && partial.has_beta) {
      (kind[0] == 'G' ? out_.ionosphere.gps : out_.ionosphere.beidou) =
          KlobucharCoefficients{partial.alpha, partial.beta};
    }
  }

  void handleRecord(const RecordLines& r) {
    const std::string_view first = r.lines.front();
    const auto system = systemFromLetter(first[0]);
    const OrRefusal<int> prn = parseRinexInt(rinexField(first, 1, 2));
    if (!prn || *prn < 1 || *prn > 63) {
      error(r.first_line, fmt::format("satellite '{}' is not a system letter and a number 1..63: record dropped",
                                      rinexField(first, 0, 3)));
      return;
    }
    if (!system || *system == GnssSystem::GLONASS) {
      ++out_.skipped[system ? "GLONASS navigation records: not used (no GLONASS orbit integrator)"
                            : fmt::format("{} navigation records: constellation not estimated", first[0])];
      return;
    }
    const OrRefusal<std::optional<BroadcastEphemeris>> e = ephemeris(r, *system, *prn);
    if (!e) {
      error(r.first_line, fmt::format("{}{:02d}: {}: record dropped", first[0], *prn, e.reason()));
    } else if (*e) {
      out_.ephemerides.push_back(**e);
    }
  }

  // The ephemeris of a Keplerian record, nullopt when the record is passed over, or the refusal.
  OrRefusal<std::optional<BroadcastEphemeris>> ephemeris(const RecordLines& r, GnssSystem system, int prn) {
    auto refuse = [](std::string reason) { return Refusal{RefusalCode::InvalidValue, std::move(reason)}; };
    const RecordFields f(r);
    if (static_cast<int>(r.lines.size()) < kKeplerOrbitLines + 1)
      return refuse(fmt::format("{} lines where 8 were expected (file cut short?)", r.lines.size()));
    const OrRefusal<CalendarTime> toc_calendar = parseRinexCalendar(r.lines.front(), 4, 2);
    if (!toc_calendar) return toc_calendar.refusal();
    BroadcastEphemeris e;
    e.system = system;
    e.prn = prn;
    struct Field {
      double* target;
      int line, slot;
      const char* name;
    };
    double iode = 0, toe_sow = 0, health = 0, iodc = -1, data_sources = 0;
    const Field required[] = {
        {&e.af0, 0, 1, "clock bias"},
        {&e.af1, 0, 2, "clock drift"},
        {&e.af2, 0, 3, "clock drift rate"},
        {&iode, 1, 0, "issue of data"},
        {&e.crs, 1, 1, "Crs"},
        {&e.delta_n, 1, 2, "delta n"},
        {&e.m0, 1, 3, "M0"},
        {&e.cuc, 2, 0, "Cuc"},
        {&e.e, 2, 1, "eccentricity"},
        {&e.cus, 2, 2, "Cus"},
        {&e.sqrt_a, 2, 3, "sqrt(A)"},
        {&toe_sow, 3, 0, "toe"},
        {&e.cic, 3, 1, "Cic"},
        {&e.omega0, 3, 2, "OMEGA0"},
        {&e.cis, 3, 3, "Cis"},
        {&e.i0, 4, 0, "i0"},
        {&e.crc, 4, 1, "Crc"},
        {&e.omega, 4, 2, "omega"},
        {&e.omega_dot, 4, 3, "OMEGA DOT"},
        {&e.idot, 5, 0, "IDOT"},
        {&health, 6, 1, "health"},
        {&e.group_delay_1, 6, 2, "group delay"},
    };
    for (const Field& field : required) {
      const OrRefusal<double> v = f.get(field.line, field.slot, field.name);
      if (!v) return v.refusal();
      *field.target = *v;
    }
    // Far wider than any broadcast range (sqrt(A) of a GEO is 6493 m^0.5, |af0| below 2 ms): beyond,
    // the clock and the transmission time it corrects would overflow.
    if (!(e.sqrt_a > 0 && e.sqrt_a < 1e5) || !(e.e >= 0 && e.e < 1) || toe_sow < 0 || toe_sow >= 604800)
      return refuse(fmt::format("orbit out of range (sqrt(A) {}, e {}, toe {} s of week)", e.sqrt_a, e.e, toe_sow));
    if (!(std::abs(e.af0) <= 1 && std::abs(e.af1) <= 1e-3 && std::abs(e.af2) <= 1e-3))
      return refuse(fmt::format("clock out of range (af0 {} s, af1 {}, af2 {})", e.af0, e.af1, e.af2));
    if (auto bad = notWholeNumbers({{iode, "issue of data"}, {health, "health"}})) return *bad;
    e.toe_sow = toe_sow;
    e.iode = static_cast<int>(iode);
    e.health = static_cast<int>(health);
    GpsNanos toc = *gpsTimeFromGpstCalendar(*toc_calendar);
    switch (system) {
      case GnssSystem::GPS: {
        const OrRefusal<double> v = f.get(6, 3, "IODC");
        if (!v) return v.refusal();
        iodc = *v;
        break;
      }
      case GnssSystem::Galileo: {
        // Slot 2 is BGD(E5a,E1), slot 3 BGD(E5b,E1): canyon's group_delay_1 is the E1/E5b one.
        const OrRefusal<double> e5b = f.get(6, 3, "BGD E5b/E1");
        if (!e5b) return e5b.refusal();
        e.group_delay_2 = e.group_delay_1;
        e.group_delay_1 = *e5b;
        data_sources = f.optional(5, 1, 0);
        if (auto bad = notWholeNumbers({{data_sources, "data sources"}})) return *bad;
        const int sources = static_cast<int>(data_sources);
        if ((sources & 0x5) == 0 && (sources & 0x2) != 0) {
          ++out_.skipped["Galileo F/NAV records: not used (their clock is for E5a; I/NAV's serves E1)"];
          return std::optional<BroadcastEphemeris>();
        }
        e.health &= 0x7;  // E1-B data validity and signal health (the signal canyon uses)
        break;
      }
      case GnssSystem::BeiDou: {
        const OrRefusal<double> tgd2 = f.get(6, 3, "TGD2");
        if (!tgd2) return tgd2.refusal();
        e.group_delay_2 = *tgd2;
        iodc = f.optional(7, 1, -1);
        toc -= kBeidouMinusGpsNanos;  // the epoch is in BDT
        break;
      }
      case GnssSystem::GLONASS: break;
    }
    if (auto bad = notWholeNumbers({{iodc, "IODC / AODC"}})) return *bad;
    e.iodc = static_cast<int>(iodc);
    e.toc = toc;
    e.toe =
        system == GnssSystem::BeiDou ? nearestGpsTimeWithBeidouSow(toc, toe_sow) : nearestGpsTimeWithTow(toc, toe_sow);
    return std::optional<BroadcastEphemeris>(e);
  }

  void error(int line, std::string reason) {
    out_.issues.push_back(LogIssue{source_, line, IssueSeverity::Error, std::move(reason)});
  }

  struct PartialKlobuchar {
    std::array<double, 4> alpha{}, beta{};
    bool has_alpha = false, has_beta = false;
  };

  LineSource lines_;
  std::string source_;
  RinexNavigation out_;
  PartialKlobuchar gps_, beidou_;
};

}  // namespace

RinexNavigation readRinexNavigation(std::istream& in, const std::string& source_name) {
  return NavigationReader(in, source_name).read();
}

}  // namespace canyon
