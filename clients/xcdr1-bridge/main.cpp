// canyon-xcdr1-bridge: lets DDS programs that speak only XCDR1 talk to canyon. canyon's types are
// @appendable, which Cyclone DDS 0.10 writes and reads as XCDR2 only; Fast DDS 2.9 serialises
// XCDR1 and never announces another data representation, so Cyclone does not match its readers
// and writers with canyon's (docs/dds.md, "Other DDS implementations"). The bridge holds two
// participants on one domain: one with canyon's types, one with their @final twins (XCDR1 on the
// wire, the same bytes an XCDR1 peer's appendable types have), and relays every input topic from
// the XCDR1 side to canyon and every output topic back. Runs until SIGINT/SIGTERM.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <thread>
#include <vector>

#include "canyon_xcdr1.h"  // the @final twin, generated at build time
#include "clients/common/stop_signal.h"
#include "clients/xcdr1-bridge/relay.h"
#include "idl/dds.h"

namespace {

using namespace canyon;

constexpr int kExitOk = 0, kExitDdsError = 1, kExitUsage = 2;

enum class Direction { ToCanyon, FromCanyon };

struct Participants {
  dds_entity_t canyon, xcdr1;
};

// The XCDR1 side is TRANSIENT_LOCAL: a reader there gets what a peer's writer wrote before the
// two had matched (Fast DDS reports a match before the other side has it; with a volatile reader
// the first samples were lost), and a writer there gives a late reader the newest per instance.
Qos xcdr1SideQos(QosProfile profile) {
  Qos qos = Qos::forProfile(profile);
  dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  return qos;
}

// The twin's C struct is canyon's member for member; the sizes guard against a drift.
template <class Canyon, class Twin>
Relay relay(const Participants& p, Direction d, const dds_topic_descriptor_t& twin) {
  static_assert(sizeof(Canyon) == sizeof(Twin), "the XCDR1 twin must have canyon's layout");
  const dds_topic_descriptor_t& own = *TopicTraits<Canyon>::descriptor();
  const QosProfile profile = TopicTraits<Canyon>::profile;
  const Qos canyon_qos = Qos::forProfile(profile), xcdr1_qos = xcdr1SideQos(profile);
  const char* name = TopicTraits<Canyon>::name;
  if (d == Direction::ToCanyon) return Relay(p.xcdr1, twin, xcdr1_qos, p.canyon, own, canyon_qos, name, profile);
  return Relay(p.canyon, own, canyon_qos, p.xcdr1, twin, xcdr1_qos, name, profile);
}

std::vector<Relay> allRelays(const Participants& p) {
  std::vector<Relay> r;
  const auto in = Direction::ToCanyon, out = Direction::FromCanyon;
  r.push_back(relay<canyon_v1_ImuSample, canyon_xcdr1_v1_ImuSample>(p, in, canyon_xcdr1_v1_ImuSample_desc));
  r.push_back(relay<canyon_v1_PseudorangeEpoch, canyon_xcdr1_v1_PseudorangeEpoch>(
      p, in, canyon_xcdr1_v1_PseudorangeEpoch_desc));
  r.push_back(relay<canyon_v1_PositionFix, canyon_xcdr1_v1_PositionFix>(p, in, canyon_xcdr1_v1_PositionFix_desc));
  r.push_back(
      relay<canyon_v1_OdometrySample, canyon_xcdr1_v1_OdometrySample>(p, in, canyon_xcdr1_v1_OdometrySample_desc));
  r.push_back(
      relay<canyon_v1_ControlRequest, canyon_xcdr1_v1_ControlRequest>(p, in, canyon_xcdr1_v1_ControlRequest_desc));
  r.push_back(relay<canyon_v1_Estimate, canyon_xcdr1_v1_Estimate>(p, out, canyon_xcdr1_v1_Estimate_desc));
  r.push_back(
      relay<canyon_v1_SmoothedWindow, canyon_xcdr1_v1_SmoothedWindow>(p, out, canyon_xcdr1_v1_SmoothedWindow_desc));
  r.push_back(relay<canyon_v1_FinalState, canyon_xcdr1_v1_FinalState>(p, out, canyon_xcdr1_v1_FinalState_desc));
  r.push_back(relay<canyon_v1_Residuals, canyon_xcdr1_v1_Residuals>(p, out, canyon_xcdr1_v1_Residuals_desc));
  r.push_back(relay<canyon_v1_Diagnostic, canyon_xcdr1_v1_Diagnostic>(p, out, canyon_xcdr1_v1_Diagnostic_desc));
  r.push_back(relay<canyon_v1_Status, canyon_xcdr1_v1_Status>(p, out, canyon_xcdr1_v1_Status_desc));
  r.push_back(relay<canyon_v1_EpochAck, canyon_xcdr1_v1_EpochAck>(p, out, canyon_xcdr1_v1_EpochAck_desc));
  r.push_back(
      relay<canyon_v1_ControlReply, canyon_xcdr1_v1_ControlReply>(p, out, canyon_xcdr1_v1_ControlReply_desc));
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"canyon-xcdr1-bridge: relay canyon's topics between canyon (XCDR2) and DDS peers that speak only XCDR1 "
               "(Fast DDS 2.9): inputs from them to canyon-server, outputs back (docs/dds.md)."};
  app.footer(
      "Runs until SIGINT/SIGTERM, then prints how many samples each topic relayed.\n"
      "Exit status: 0 stopped by a signal; 1 DDS error; 2 bad command line.\n"
      "DDS: with CYCLONEDDS_URI unset the bundled loopback-only config is used (see docs/dds.md).");
  int domain = 0;
  app.add_option("--domain", domain, "DDS domain id (both sides)")->check(CLI::Range(0, 232))->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }

  installStopHandlers();
  try {
    std::cerr << ensureDdsConfig() << "\n";
    Participant canyon_side(domain), xcdr1_side(domain);
    std::vector<Relay> relays = allRelays({canyon_side.handle(), xcdr1_side.handle()});
    std::vector<dds_instance_handle_t> own;
    for (const Relay& r : relays) own.push_back(r.writerHandle());
    std::cerr << fmt::format("canyon-xcdr1-bridge: relaying {} topics on DDS domain {}\n", relays.size(), domain);
    while (stopSignal().load() == 0) {
      std::size_t moved = 0;
      for (Relay& r : relays) moved += r.pump(own, stopSignal());
      if (moved == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    for (const Relay& r : relays)
      std::cerr << fmt::format("  {}: {} samples relayed ({} writes repeated)\n", r.name(), r.relayed(), r.retries());
  } catch (const DdsError& e) {
    std::cerr << "canyon-xcdr1-bridge: " << e.what() << "\n";
    return kExitDdsError;
  }
  return kExitOk;
}
