#pragma once
// A GNSS sample as the server queues it: a pseudorange epoch or a position fix of one vehicle,
// with the seq it carried on its topic (echoed in the EpochAck and in diagnostics).
#include <cstdint>
#include <string_view>
#include <variant>

#include "solver/measurements.h"

namespace canyon {

enum class GnssSource { Pseudoranges, Fix };

std::string_view gnssSourceName(GnssSource source);  // "pseudorange epoch", "position fix"

struct GnssEpoch {
  std::uint64_t seq = 0;
  std::variant<PseudorangeEpoch, PositionFix> data;

  GnssSource source() const { return data.index() == 0 ? GnssSource::Pseudoranges : GnssSource::Fix; }
  GpsNanos time() const {
    return std::visit([](const auto& d) { return d.time; }, data);
  }
};

}  // namespace canyon
