#include "clients/sim/simulated_truth.h"

namespace canyon {

std::string_view signalPathName(SignalPath path) {
  switch (path) {
    case SignalPath::LineOfSight: return "LOS";
    case SignalPath::Multipath: return "multipath";
    case SignalPath::NonLineOfSight: return "NLOS";
  }
  return "?";
}

}  // namespace canyon
