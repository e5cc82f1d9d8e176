#include "solver/factors/strapdown_offsets.h"

#include <stdexcept>

namespace canyon {

void StrapdownOffsets::check(const char* factor, const std::vector<const VecX*>& states) const {
  if (states.size() != 2)
    throw std::invalid_argument(std::string(factor) + ": needs two states, got " + std::to_string(states.size()));
  for (const VecX* s : states)
    if (s->size() != dimension)
      throw std::invalid_argument(std::string(factor) + ": needs strapdown states of " + std::to_string(dimension) +
                                  " entries (its coupling), got one of " + std::to_string(s->size()));
}

}  // namespace canyon
