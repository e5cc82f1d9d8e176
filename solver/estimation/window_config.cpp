#include "solver/estimation/window_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace canyon {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& why) {
  throw std::runtime_error(source + ": " + key + ": " + why);
}

AdaptiveWindowOptions readAdaptiveWindow(const YAML::Node& node, const std::string& source) {
  AdaptiveWindowOptions a;
  const std::string path = "smoother.adaptive_window";
  if (!node.IsDefined() || node.IsNull()) return a;
  if (!node.IsMap()) fail(source, path, "must be a map");
  const std::pair<const char*, double*> fields[] = {{"min_s", &a.min_s}, {"max_s", &a.max_s}, {"step_s", &a.step_s},
                                                   {"recent_s", &a.recent_s}, {"false_alarm", &a.false_alarm}};
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    double* field = nullptr;
    for (const auto& [name, target] : fields)
      if (key == name) field = target;
    if (!field) fail(source, path + "." + key, "unknown key");
    try {
      *field = kv.second.as<double>();
    } catch (const YAML::Exception&) {
      fail(source, path + "." + key, "must be a number");
    }
  }
  if (const auto problem = a.problem()) fail(source, path, *problem);
  return a;
}

}  // namespace

EstimatorConfig parseEstimatorConfig(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(source + ": not valid YAML: " + e.what());
  }
  EstimatorConfig out;
  // Const lookups: a non-const operator[] would insert the key.
  YAML::Node smoother = root.IsMap() ? static_cast<const YAML::Node&>(root)["smoother"] : YAML::Node();
  if (smoother.IsDefined() && smoother.IsMap()) {
    const YAML::Node& lookup = smoother;
    out.window.adaptive_window = readAdaptiveWindow(lookup["adaptive_window"], source);
    const YAML::Node window = lookup["window"];
    out.window.adaptive = window.IsDefined() && window.IsScalar() && window.Scalar() == "adaptive";
    // The estimator options take a fixed window: an adaptive one starts at its longest.
    if (out.window.adaptive) smoother["window"] = out.window.adaptive_window.max_s;
  }
  std::ostringstream rest;
  rest << root;
  out.estimator = parseEstimatorOptions(root.IsDefined() && !root.IsNull() ? rest.str() : yaml_text, source);
  return out;
}

EstimatorConfig loadEstimatorConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  return parseEstimatorConfig(text.str(), path);
}

}  // namespace canyon
