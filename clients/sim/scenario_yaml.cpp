#include "clients/sim/scenario_yaml.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "clients/sim/scenario_fields.h"

namespace canyon {
namespace {

std::string where(const std::string& source, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return source;
  return fmt::format("{}:{}", source, mark.line + 1);
}

std::set<std::string> sectionNames() {
  ScenarioOptions defaults;
  std::set<std::string> out;
  for (const ScenarioField& f : scenarioFields(defaults)) {
    const auto dot = f.key.find('.');
    if (dot != std::string::npos) out.insert(f.key.substr(0, dot));
  }
  return out;
}

void applyScalar(ScenarioOptions& options, const std::string& source, const std::string& key, const YAML::Node& value) {
  if (!value.IsScalar()) {
    throw std::runtime_error(fmt::format("{}: {}: expected a single value, got {}", where(source, value), key,
                                         value.IsNull() ? "nothing" : "a list or mapping"));
  }
  try {
    setScenarioValue(options, key, value.Scalar());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}: {}", where(source, value), e.what()));
  }
}

}  // namespace

ScenarioOptions parseScenario(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(fmt::format("{}:{}: not valid YAML: {}", source, e.mark.line + 1, e.msg));
  }
  ScenarioOptions options;
  if (root.IsNull()) {
    validateScenario(options);
    return options;
  }
  if (!root.IsMap()) throw std::runtime_error(fmt::format("{}: a scenario file must be a mapping of keys", source));

  const std::set<std::string> sections = sectionNames();
  std::set<std::string> seen;
  auto once = [&](const std::string& key, const YAML::Node& node) {
    if (!seen.insert(key).second) {
      throw std::runtime_error(fmt::format("{}: {}: given twice", where(source, node), key));
    }
  };
  for (const auto& entry : root) {
    const std::string name = entry.first.as<std::string>();
    const YAML::Node& value = entry.second;
    once(name, entry.first);
    if (sections.count(name)) {
      if (value.IsNull()) continue;  // an empty section keeps its defaults
      if (!value.IsMap()) {
        throw std::runtime_error(fmt::format("{}: {}: a section must be a mapping of keys", where(source, value), name));
      }
      for (const auto& item : value) {
        const std::string key = name + "." + item.first.as<std::string>();
        once(key, item.first);
        applyScalar(options, source, key, item.second);
      }
    } else {
      applyScalar(options, source, name, value);
    }
  }
  try {
    validateScenario(options);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}: {}", source, e.what()));
  }
  return options;
}

ScenarioOptions loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the scenario file", path));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(fmt::format("{}: cannot read the scenario file", path));
  return parseScenario(text.str(), path);
}

std::string scenarioYaml(const ScenarioOptions& options) {
  ScenarioOptions copy = options;
  std::string out;
  std::string section;
  for (const ScenarioField& f : scenarioFields(copy)) {
    const auto dot = f.key.find('.');
    std::string value = scenarioValueText(f);
    if (std::holds_alternative<std::string*>(f.value)) value = YAML::Dump(YAML::Node(value));  // quoted if needed
    if (dot == std::string::npos) {
      out += fmt::format("{}: {}\n", f.key, value);
      continue;
    }
    const std::string this_section = f.key.substr(0, dot);
    if (this_section != section) {
      section = this_section;
      out += fmt::format("{}:\n", section);
    }
    out += fmt::format("  {}: {}\n", f.key.substr(dot + 1), value);
  }
  return out;
}

}  // namespace canyon
