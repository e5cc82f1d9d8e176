#pragma once
// The server's output samples (idl/canyon.idl) built from estimator results. Nothing here is NaN
// or infinite on the wire: a batch window travels as batch = true with window_s = 0, and variances
// the estimators did not compute (every state's but the newest's) travel as -1.
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "idl/canyon.h"
#include "idl/owned_sample.h"
#include "server/gnss_epoch.h"
#include "solver/estimation/adaptive_window.h"
#include "solver/estimation/estimator.h"
#include "solver/window.h"

namespace canyon {

// Who an output is from, and what was in force.
struct OutputContext {
  std::string_view vehicle_id;
  EstimatorKind kind = EstimatorKind::EkfLc;
  std::optional<Window> window;  // none for a filter
  std::uint8_t clock_mask = 0;  // systems whose clock bias is estimated (tight coupling)
  bool adaptive_window = false;  // window was chosen by the adaptive policy (Estimate.adaptive_window)
};

// The appended adaptive fields of ControlReply and EstimatorStatus: the flag and the bounds, all
// false / 0 for a fixed window or a filter.
void putAdaptiveWindow(const std::optional<AdaptiveWindowOptions>& adaptive, bool& flag, double& min_s, double& max_s);

// degraded_reasons: EpochResult::degraded (solver/estimation/degraded.h), the wire's DEGRADED_* bits.
OwnedSample<canyon_v1_Estimate> makeEstimate(const OutputContext& context, const StateEstimate& newest,
                                             std::uint64_t seq, std::uint32_t degraded_reasons = 0);
// The newest MAX_WINDOW_STATES states when the window holds more (total_states says how many).
OwnedSample<canyon_v1_SmoothedWindow> makeSmoothedWindow(const OutputContext& context,
                                                         const std::vector<StateEstimate>& window,
                                                         std::uint64_t seq);
OwnedSample<canyon_v1_FinalState> makeFinalState(const OutputContext& context, const StateEstimate& departed,
                                                 std::uint64_t seq);
// `at`: the state the residuals were evaluated at (its position orients the ENU axes for LC).
OwnedSample<canyon_v1_Residuals> makeResiduals(const OutputContext& context, GpsNanos time,
                                               const EpochResiduals& residuals, const StateEstimate& at,
                                               std::uint64_t seq);
// used: false when the epoch was rejected or no estimator could use it.
OwnedSample<canyon_v1_EpochAck> makeEpochAck(std::string_view vehicle_id, GnssSource source,
                                             std::uint64_t epoch_seq, GpsNanos time, bool used, std::uint64_t seq);

}  // namespace canyon
