#pragma once
// The scenario's keys as data: one entry per option, "section.key" (or "key" at the top level),
// pointing into a ScenarioOptions. The YAML reader, the YAML writer and canyon-sim's --set flag all
// walk this one list, so a new option is added in exactly two places: its struct and this list.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "clients/sim/scenario.h"

namespace canyon {

struct ScenarioField {
  std::string key;  // "imu.rate_hz"
  std::variant<double*, int*, bool*, std::uint64_t*, std::string*> value;
};

// The fields of `options` in the order of the bundled scenario file.
std::vector<ScenarioField> scenarioFields(ScenarioOptions& options);

// Sets one field from text ("0.5", "true", "42"); throws std::runtime_error naming the key when
// the key is unknown or the text is not a value of the field's type.
void setScenarioValue(ScenarioOptions& options, const std::string& key, const std::string& text);

// The field's current value as text that setScenarioValue reads back exactly.
std::string scenarioValueText(const ScenarioField& field);

}  // namespace canyon
