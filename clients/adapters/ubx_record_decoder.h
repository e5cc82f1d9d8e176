#pragma once
// The u-blox receiver as a source of canyon records: UBX bytes in (fed in chunks as they arrive
// from a file, a pipe or a serial port), GNSS pseudorange epochs and position fixes out, in
// arrival order. RXM-SFRBX subframes feed the ephemeris and ionosphere decoders (GPS LNAV,
// Galileo I/NAV, BeiDou D1); every RXM-RAWX becomes one PseudorangeEpoch (pseudorange_builder.h);
// every NAV-PVT becomes one PositionFix (ubx_nav_pvt.h) unless the fix source says otherwise.
// Other messages are counted and passed over. Bad frames and messages never stop the decoding:
// each is counted under its reason and the first ones are kept as "source:offset N: reason".
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "clients/adapters/pseudorange_builder.h"
#include "clients/adapters/ubx_frame.h"
#include "clients/adapters/ubx_nav_pvt.h"
#include "solver/gnss/ephemeris_beidou_d1.h"
#include "solver/gnss/ephemeris_galileo_inav.h"
#include "solver/gnss/ephemeris_gps_lnav.h"
#include "solver/gnss/ephemeris_store.h"
#include "solver/gnss/klobuchar.h"
#include "solver/log/log_record.h"

namespace canyon {

enum class FixSource {
  NavPvt,  // the receiver's NAV-PVT solution (default)
  Spp,     // canyon's single point solution of each built epoch (solver/gnss/spp.h)
  None,    // no FIX records
};

struct UbxRecordDecoderOptions {
  UbxFrameReaderOptions frames;
  PseudorangeBuilderOptions pseudoranges;
  EphemerisStoreOptions ephemerides;
  NavPvtFixOptions fix;
  FixSource fix_source = FixSource::NavPvt;
  // Known Klobuchar coefficients to start with (e.g. from another source); those decoded from
  // the data replace them.
  IonosphereCoefficients initial_ionosphere;
  std::size_t max_problem_messages = 100;  // "source:offset N: reason" lines kept
};

struct UbxDecodeSummary {
  std::map<std::string, std::uint64_t> messages;  // "RXM-RAWX" -> frames, unknown ones as "0x0a 0x04"
  UbxFrameStats frames;
  int gnss_epochs = 0;  // PseudorangeEpochs returned
  int fixes = 0;        // PositionFixes returned
  std::map<std::string, int> skipped;  // reason -> messages (or epochs) not turned into records
  std::array<int, kNumSystems> ephemerides{};  // distinct ephemerides decoded, per system
  std::array<int, 3> carrier_solutions{};      // NAV-PVT epochs by carrSoln: none, float, fixed
  std::vector<std::string> problems;           // "source:offset N: reason", the first max_problem_messages
  std::uint64_t problem_count = 0;
  std::string ionosphere_source = "none";      // coefficients of the last epoch: "GPS", "BeiDou", "given" or "none"
};

class UbxRecordDecoder {
 public:
  explicit UbxRecordDecoder(std::string source_name, UbxRecordDecoderOptions options = {});

  // Decodes what the bytes complete; records come out in arrival order. GNSS epochs and fixes
  // each strictly increase in time (a message that would go back in time is skipped).
  std::vector<LogRecord> feed(const std::uint8_t* data, std::size_t size);
  // End of input: reports a frame cut by the end and decodes anything left.
  std::vector<LogRecord> finish();

  // Summary with the builder's per-signal books merged in.
  UbxDecodeSummary summary() const;
  const EphemerisStore& ephemerides() const { return store_; }
  const PseudorangeBuildSummary& pseudorangeSummary() const { return builder_.summary(); }

 private:
  void drain(std::vector<LogRecord>& out);
  void handle(const UbxFrame& frame, std::vector<LogRecord>& out);
  void handleRawx(const UbxFrame& frame, std::vector<LogRecord>& out);
  void handleSfrbx(const UbxFrame& frame);
  void handleNavPvt(const UbxFrame& frame, std::vector<LogRecord>& out);
  void handleNavDop(const UbxFrame& frame);
  void useNavResult(const NavMessageResult& r, GnssSystem system, int prn, const UbxFrame& frame);
  void problem(std::uint64_t offset, const std::string& reason);
  void skip(const std::string& reason) { ++summary_.skipped[reason]; }
  std::optional<GpsNanos> referenceTime() const;

  std::string source_;
  UbxRecordDecoderOptions options_;
  UbxFrameReader frames_;
  EphemerisStore store_;
  GpsLnavDecoder gps_;
  GalileoInavDecoder galileo_;
  BeidouD1Decoder beidou_;
  IonosphereCoefficients ionosphere_;
  std::string gps_coefficients_origin_ = "none", beidou_coefficients_origin_ = "none";  // "given" or the system
  PseudorangeBuilder builder_;
  UbxDecodeSummary summary_;
  std::optional<GpsNanos> last_epoch_time_;
  std::optional<GpsNanos> last_fix_time_;
  std::optional<NavDop> last_dop_;
  std::optional<GpsNanos> utc_reference_;  // from a NAV-PVT date when no RAWX came yet
};

}  // namespace canyon
