#include "solver/estimation/smoother_factory.h"

#include "solver/estimation/window_smoother.h"
#include "solver/incremental/incremental_smoother.h"

namespace canyon {

std::unique_ptr<Smoother> makeSmoother(const EstimatorOptions& options) {
  if (options.smoother.backend == SmootherBackend::Incremental)
    return std::make_unique<IncrementalSmoother>(options.smoother, options.retention_s);
  return std::make_unique<WindowSmoother>(options.smoother, options.retention_s);
}

}  // namespace canyon
