#pragma once
// The estimator codes of the wire (ESTIMATOR_* in idl/canyon.idl) and the solver's EstimatorKind.
#include <cstdint>
#include <optional>

#include "solver/estimation/estimator.h"

namespace canyon {

std::uint8_t wireEstimatorCode(EstimatorKind kind);
// nullopt for ESTIMATOR_ALL and for codes this build does not know.
std::optional<EstimatorKind> estimatorKindFromWire(std::uint8_t code);

}  // namespace canyon
