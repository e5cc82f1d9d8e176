#pragma once
// Scenario files: YAML with the keys of scenario_fields.h, top-level keys plus one mapping per
// section (drive, city, constellation, atmosphere, signal, clock, imu). Keys left out keep their
// defaults. Unknown keys, duplicate keys, wrong types and invalid values are errors that name the
// file, the line and the key (std::runtime_error). The loaded scenario is validated.
#include <string>

#include "clients/sim/scenario.h"

namespace canyon {

ScenarioOptions loadScenario(const std::string& yaml_path);

// The same from text; `source_name` stands for the file in messages.
ScenarioOptions parseScenario(const std::string& yaml_text, const std::string& source_name);

// Every option of `options` as a scenario file that parseScenario reads back to the same values.
std::string scenarioYaml(const ScenarioOptions& options);

}  // namespace canyon
