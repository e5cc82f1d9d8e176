#include "idl/codes.h"

namespace canyon::wire {

namespace {
constexpr std::string_view kEstimatorNames[] = {"ekf-lc", "ekf-tc", "fgo-lc", "fgo-tc"};
constexpr std::string_view kCommandNames[] = {"get_window", "set_window", "enable", "disable",
                                              "reset",      "get_progress"};
constexpr int kNumCommands = sizeof(kCommandNames) / sizeof(kCommandNames[0]);
constexpr int kNumEstimators = sizeof(kEstimatorNames) / sizeof(kEstimatorNames[0]);
}  // namespace

// kEstimatorNames is indexed by estimator code.
static_assert(canyon_v1_ESTIMATOR_EKF_LC == 0 && canyon_v1_ESTIMATOR_EKF_TC == 1 &&
              canyon_v1_ESTIMATOR_FGO_LC == 2 && canyon_v1_ESTIMATOR_FGO_TC == 3);
// kCommandNames is indexed by command code.
static_assert(canyon_v1_COMMAND_GET_WINDOW == 0 && canyon_v1_COMMAND_SET_WINDOW == 1 &&
              canyon_v1_COMMAND_ENABLE == 2 && canyon_v1_COMMAND_DISABLE == 3 &&
              canyon_v1_COMMAND_RESET == 4 && canyon_v1_COMMAND_GET_PROGRESS == 5);

std::string_view estimatorName(Estimator e) { return kEstimatorNames[code(e)]; }

std::optional<Estimator> estimatorFromName(std::string_view name) {
  for (int i = 0; i < kNumEstimators; ++i) {
    if (kEstimatorNames[i] == name) return static_cast<Estimator>(i);
  }
  return std::nullopt;
}

std::optional<Estimator> estimatorFromCode(std::uint8_t code) {
  if (code >= kNumEstimators) return std::nullopt;
  return static_cast<Estimator>(code);
}

std::string_view commandName(Command c) { return kCommandNames[code(c)]; }

std::optional<Command> commandFromName(std::string_view name) {
  for (int i = 0; i < kNumCommands; ++i) {
    if (kCommandNames[i] == name) return static_cast<Command>(i);
  }
  return std::nullopt;
}

std::optional<Command> commandFromCode(std::uint8_t code) {
  if (code >= kNumCommands) return std::nullopt;
  return static_cast<Command>(code);
}

}  // namespace canyon::wire
