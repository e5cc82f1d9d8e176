#pragma once
// The signal canyon uses of each satellite in a RINEX 3 epoch: the first pseudorange code of the
// system's preference list that the satellite has, the same signals as the UBX path
// (pseudorange_builder.h) so that both give the same epochs:
//   GPS      C1C (L1 C/A)                     LNAV clock minus TGD
//   Galileo  C1C, C1X, C1B (E1)               I/NAV clock minus BGD(E1,E5b)
//   BeiDou   C2I (B1I; C1I in RINEX 3.01), C6I (B3I)   B1I minus TGD1; B3I none (the clock's reference)
//   GLONASS  none: no GLONASS orbit model (the UBX path leaves them out too)
// C/N0 and Doppler come from the S and D codes of the same band and attribute.
#include <map>
#include <string>
#include <vector>

#include "clients/adapters/pseudorange_builder.h"
#include "clients/adapters/rinex_observation.h"

namespace canyon {

// One TrackedSignal per satellite that has a usable pseudorange (in epoch order); what is left
// out is counted in *skipped under its reason.
std::vector<TrackedSignal> chooseRinexSignals(const RinexEpoch& epoch, std::map<std::string, int>* skipped);

}  // namespace canyon
