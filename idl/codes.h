#pragma once
// The estimator and command octet codes of the wire contract (idl/canyon.idl) as C++ enums, with
// names for command lines and logs. (The system codes map to the solver's GnssSystem, so they live
// with the conversions: idl/conversions/system_code.h.) *FromCode() returns nullopt for a code
// this build does not know (a newer peer), so the receiver can refuse the sample with a reason
// instead of misreading it. The list of estimators is the solver's kAllEstimators
// (solver/estimation/estimator.h); the contract keeps none of its own, only the codes.
#include <cstdint>
#include <optional>
#include <string_view>

#include "idl/canyon.h"

namespace canyon::wire {

enum class Estimator : std::uint8_t {
  EkfLc = canyon_v1_ESTIMATOR_EKF_LC,
  EkfTc = canyon_v1_ESTIMATOR_EKF_TC,
  FgoLc = canyon_v1_ESTIMATOR_FGO_LC,
  FgoTc = canyon_v1_ESTIMATOR_FGO_TC,
};
inline std::uint8_t code(Estimator e) { return static_cast<std::uint8_t>(e); }
// The EKFs filter: they have no window (their window fields are 0 on the wire).
inline bool isFilter(Estimator e) { return e == Estimator::EkfLc || e == Estimator::EkfTc; }
std::string_view estimatorName(Estimator e);  // "ekf-lc", "ekf-tc", "fgo-lc", "fgo-tc"
std::optional<Estimator> estimatorFromName(std::string_view name);
std::optional<Estimator> estimatorFromCode(std::uint8_t code);  // not ESTIMATOR_ALL

enum class Command : std::uint8_t {
  GetWindow = canyon_v1_COMMAND_GET_WINDOW,
  SetWindow = canyon_v1_COMMAND_SET_WINDOW,
  Enable = canyon_v1_COMMAND_ENABLE,
  Disable = canyon_v1_COMMAND_DISABLE,
  Reset = canyon_v1_COMMAND_RESET,
  GetProgress = canyon_v1_COMMAND_GET_PROGRESS,
};
inline std::uint8_t code(Command c) { return static_cast<std::uint8_t>(c); }
std::string_view commandName(Command c);  // "get_window", "set_window", "enable", "disable", "reset", "get_progress"
std::optional<Command> commandFromName(std::string_view name);
std::optional<Command> commandFromCode(std::uint8_t code);

}  // namespace canyon::wire
