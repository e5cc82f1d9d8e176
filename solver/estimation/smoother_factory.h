#pragma once
// Builds the smoother the options ask for (SmootherOptions::backend).
#include <memory>

#include "solver/estimation/estimator_options.h"
#include "solver/estimation/smoother.h"

namespace canyon {

std::unique_ptr<Smoother> makeSmoother(const EstimatorOptions& options);

}  // namespace canyon
