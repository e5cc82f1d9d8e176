#pragma once
// Rows of a recording (solver/evaluation/recording.h) from the server's output samples.
//   Estimate   -> one estimates row, kind realtime (an EKF's filtered state or the newest state of
//                 an FGO window) with the window in force (none for an EKF).
//   FinalState -> one estimates row, kind final. The wire carries only the diagonal of its
//                 covariance, so the row's covariance cells stay empty rather than invent the
//                 off-diagonal terms; its window is the one the estimator last published
//                 (0 s when none was seen, as recordings have always had it).
//   Residuals  -> one row per satellite (TC), or three rows (system L, ECEF axes x, y, z) rotated
//                 from the wire's ENU residual at the estimate's position (LC; sigma stays empty,
//                 as the wire's sigmas are per ENU axis).
//   Status     -> one status row per estimator; rejected is the sum over the input topics.
// Each function throws std::invalid_argument naming the field when the sample cannot become a
// valid row (unknown estimator code, non-finite number, ...).
#include <optional>
#include <vector>

#include "idl/canyon.h"
#include "solver/evaluation/recording.h"
#include "solver/geodesy.h"

namespace canyon {

RecordedEstimate estimateRow(const canyon_v1_Estimate& sample);
RecordedEstimate finalStateRow(const canyon_v1_FinalState& sample, const std::optional<Window>& last_published);
// `frame`: geodetic position the ENU residual of an LC sample is expressed at (unused for TC).
std::vector<RecordedResidual> residualRows(const canyon_v1_Residuals& sample, const Geodetic& frame);
std::vector<RecordedStatus> statusRows(const canyon_v1_Status& sample);

// True when the sample is from a loosely coupled estimator and carries an ENU position residual,
// i.e. residualRows needs the estimate's position for its frame.
bool needsFrame(const canyon_v1_Residuals& sample);

}  // namespace canyon
