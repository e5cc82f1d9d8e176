#pragma once
// canyon's DDS topic names (wire contract v1). Letters, digits and '_' only: Cyclone accepts '/'
// too, but other DDS implementations do not, and these names must work with any of them.
namespace canyon::topics {

// Inputs to the server.
inline constexpr char kImu[] = "canyon_v1_imu";
inline constexpr char kPseudorangeEpoch[] = "canyon_v1_pseudorange_epoch";
inline constexpr char kPositionFix[] = "canyon_v1_position_fix";
inline constexpr char kOdometry[] = "canyon_v1_odometry";

// Outputs of the server.
inline constexpr char kEstimate[] = "canyon_v1_estimate";
inline constexpr char kSmoothedWindow[] = "canyon_v1_smoothed_window";
inline constexpr char kFinalState[] = "canyon_v1_final_state";
inline constexpr char kResiduals[] = "canyon_v1_residuals";
inline constexpr char kStatus[] = "canyon_v1_status";
inline constexpr char kDiagnostic[] = "canyon_v1_diagnostic";
inline constexpr char kEpochAck[] = "canyon_v1_epoch_ack";

// Control: requests to the server, replies from it.
inline constexpr char kControlRequest[] = "canyon_v1_control_request";
inline constexpr char kControlReply[] = "canyon_v1_control_reply";

}  // namespace canyon::topics
