#include <fmt/format.h>

#include "solver/core/smoother.h"

namespace canyon {

std::string_view terminationName(SmootherTermination t) {
  switch (t) {
    case SmootherTermination::NoStates: return "no states";
    case SmootherTermination::Converged: return "converged";
    case SmootherTermination::IterationLimit: return "iteration limit";
    case SmootherTermination::NoProgress: return "no progress";
    case SmootherTermination::SolveFailed: return "solve failed";
  }
  return "?";
}

std::string SmootherSummary::briefReport() const {
  std::string line = fmt::format("{}: {} iteration{}, cost {:.6g} -> {:.6g}", terminationName(termination), iterations,
                                 iterations == 1 ? "" : "s", initial_cost, final_cost);
  if (marginalized > 0) line += fmt::format(", {} marginalized", marginalized);
  if (restored > 0) line += fmt::format(", {} restored", restored);
  if (relinearized > 0) line += fmt::format(", {} relinearized", relinearized);
  if (rank_deficiency > 0) line += fmt::format(", rank deficiency {}", rank_deficiency);
  if (!error.empty()) line += ": " + error;
  return line;
}

}  // namespace canyon
