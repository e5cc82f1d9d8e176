#pragma once
// Which Cyclone DDS configuration canyon programs run with.
//
// Cyclone DDS without a configuration multicasts discovery on the machine's first multicast-capable
// interface. canyon never runs that way: ensureDdsConfig() sets CYCLONEDDS_URI to the bundled
// loopback-only config (config/cyclonedds-loopback.xml) when it is unset or empty, and leaves a
// user's CYCLONEDDS_URI alone. It must run before the first participant is created (Cyclone reads
// the variable once) and before other threads read the environment; Participant calls it too.
// It returns one line for the caller to log:
//   "DDS: CYCLONEDDS_URI unset, using bundled loopback-only config <path>"
//   "DDS: using CYCLONEDDS_URI=<value>"
#include <string>

namespace canyon {

std::string ensureDdsConfig();

// Absolute path of the bundled loopback config, searched in this order:
//   1. $CANYON_DDS_CONFIG (must name an existing file; no fallback when it is set but wrong),
//   2. <executable dir>/../share/canyon/cyclonedds-loopback.xml (installed layout),
//   3. <executable dir>/cyclonedds-loopback.xml,
//   4. the source tree's config/cyclonedds-loopback.xml (path fixed at compile time).
// Throws std::runtime_error listing the places tried when none exists.
std::string bundledDdsConfigPath();

}  // namespace canyon
