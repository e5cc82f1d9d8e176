#pragma once
// RINEX 3 navigation files: the GPS LNAV, Galileo I/NAV and BeiDou D1/D2 broadcast ephemerides
// as canyon's BroadcastEphemeris (the type the UBX decoders fill), and the Klobuchar coefficients
// of the header's IONOSPHERIC CORR lines (GPSA/GPSB, BDSA/BDSB). Each record's epoch is its toc
// in the system's own time (GPST, GST = GPST, BDT = GPST - 14 s); toe is resolved to the week
// nearest toc. Records canyon does not use (GLONASS, which would need an orbit integrator; SBAS,
// QZSS, NavIC; Galileo F/NAV, whose clock is for E5a) are counted and passed over. A bad record
// (blank or malformed field, cut short) is dropped with "file:line: reason" and reading goes on
// with the next record; a bad header (wrong version or type, no END OF HEADER) drops the file.
#include <istream>
#include <map>
#include <string>
#include <vector>

#include "solver/gnss/gnss_ephemeris.h"
#include "solver/gnss/klobuchar.h"
#include "solver/log/log_issue.h"

namespace canyon {

struct RinexNavigation {
  double version = 0;
  std::vector<BroadcastEphemeris> ephemerides;  // in file order
  IonosphereCoefficients ionosphere;
  std::map<std::string, int> skipped;  // reason -> records passed over (not errors)
  std::vector<LogIssue> issues;        // errors: records or header lines dropped
};

RinexNavigation readRinexNavigation(std::istream& in, const std::string& source_name);

}  // namespace canyon
