#pragma once
// Builds the smoother the options ask for (SmootherOptions::backend).
#include <memory>

#include "solver/core/estimator_options.h"
#include "solver/core/smoother.h"

namespace canyon {

std::unique_ptr<Smoother> makeSmoother(const EstimatorOptions& options);

}  // namespace canyon
