#include "server/gnss_epoch.h"

namespace canyon {

std::string_view gnssSourceName(GnssSource source) {
  return source == GnssSource::Pseudoranges ? "pseudorange epoch" : "position fix";
}

}  // namespace canyon
