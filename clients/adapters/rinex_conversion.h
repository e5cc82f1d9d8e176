#pragma once
// RINEX 3 observation + navigation files to canyon records: the navigation files' ephemerides
// and Klobuchar coefficients (rinex_navigation.h), each observation epoch's chosen signals
// (rinex_signals.h) through the UBX path's pseudorange builder (pseudorange_builder.h), and,
// when asked, canyon's single point solution of each epoch as a FIX record.
#include <array>
#include <istream>
#include <map>
#include <string>
#include <vector>

#include "clients/adapters/pseudorange_builder.h"
#include "clients/adapters/rinex_navigation.h"
#include "solver/gnss/ephemeris_store.h"
#include "solver/log/log_issue.h"
#include "solver/log/log_record.h"

namespace canyon {

struct RinexConversionOptions {
  PseudorangeBuilderOptions pseudoranges;
  EphemerisStoreOptions ephemerides;
  bool spp_fixes = false;  // a FIX record (canyon's SPP) before each GNSS epoch that has one
};

struct RinexConversionSummary {
  int epochs_read = 0;                         // observation epochs read
  int gnss_epochs = 0;                         // PseudorangeEpochs returned
  int fixes = 0;                               // PositionFixes returned
  std::array<int, kNumSystems> ephemerides{};  // ephemerides read, per system
  std::string ionosphere_source = "none";      // "GPS", "BeiDou" or "none": the coefficients the builder uses
  std::map<std::string, int> skipped;          // reason -> records, satellites or signals left out
  std::vector<LogIssue> issues;                // every file's errors, file:line
};

struct RinexConversion {
  std::vector<LogRecord> records;  // in time order
  RinexConversionSummary summary;
};

// The navigation files are read first (all of them: a RINEX file holds the whole span's
// ephemerides); then the observation file epoch by epoch.
RinexConversion convertRinex(std::istream& observations, const std::string& observation_name,
                             const std::vector<RinexNavigation>& navigation,
                             const RinexConversionOptions& options = {});

}  // namespace canyon
