#include "server/estimator_codes.h"

#include "idl/codes.h"

namespace canyon {

std::uint8_t wireEstimatorCode(EstimatorKind kind) {
  switch (kind) {
    case EstimatorKind::EkfLc: return wire::code(wire::Estimator::EkfLc);
    case EstimatorKind::EkfTc: return wire::code(wire::Estimator::EkfTc);
    case EstimatorKind::FgoLc: return wire::code(wire::Estimator::FgoLc);
    case EstimatorKind::FgoTc: return wire::code(wire::Estimator::FgoTc);
  }
  return canyon_v1_ESTIMATOR_ALL;
}

std::optional<EstimatorKind> estimatorKindFromWire(std::uint8_t code) {
  const auto e = wire::estimatorFromCode(code);
  if (!e) return std::nullopt;
  switch (*e) {
    case wire::Estimator::EkfLc: return EstimatorKind::EkfLc;
    case wire::Estimator::EkfTc: return EstimatorKind::EkfTc;
    case wire::Estimator::FgoLc: return EstimatorKind::FgoLc;
    case wire::Estimator::FgoTc: return EstimatorKind::FgoTc;
  }
  return std::nullopt;
}

}  // namespace canyon
