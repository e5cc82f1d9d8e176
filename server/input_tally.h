#pragma once
// InputTally: the part of a vehicle's Status counters (per input topic) that a restarted server
// cannot count again from the samples its journal holds: the samples rejected, those lost in
// transport, and how many of the rejected ones never reached the journal (refused on arrival or
// by the time aligner). Each "published" journal mark carries the tally of that moment, so that
// after a restart the counters continue: received = samples journaled + refused before the
// journal, rejected and lost as the mark says (docs/reliability.md).
#include <cstdint>
#include <string>

#include "solver/or_refusal.h"

namespace canyon {

struct TopicTally {
  std::uint64_t rejected = 0;
  std::uint64_t lost = 0;
  std::uint64_t unjournaled = 0;  // rejected before they were released, so not in the journal
  bool operator==(const TopicTally& o) const {
    return rejected == o.rejected && lost == o.lost && unjournaled == o.unjournaled;
  }
};

struct InputTally {
  TopicTally imu, epochs, fixes, odometry;
  bool operator==(const InputTally& o) const {
    return imu == o.imu && epochs == o.epochs && fixes == o.fixes && odometry == o.odometry;
  }
};

// "imu R L U epochs R L U fixes R L U odometry R L U" and back; anything else is refused with
// the reason.
std::string tallyBody(const InputTally& tally);
OrRefusal<InputTally> tallyFromBody(const std::string& body);

}  // namespace canyon
