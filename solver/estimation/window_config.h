#pragma once
// An estimator config file (config/canyon.yaml) with the factor graphs' window policy: the
// estimator options, and whether smoother.window is adaptive with smoother.adaptive_window's
// bounds and test (solver/estimation/adaptive_window.h). The estimator options alone take a
// fixed window only; this reader takes smoother.window: adaptive and hands them the rest, with
// the smoother starting at adaptive_window.max_s.
#include <string>

#include "solver/core/estimator_options.h"
#include "solver/estimation/adaptive_window.h"

namespace canyon {

struct WindowConfig {
  bool adaptive = false;                  // smoother.window: adaptive
  AdaptiveWindowOptions adaptive_window;  // its bounds (also the defaults of a switch to adaptive)
};

struct EstimatorConfig {
  EstimatorOptions estimator;
  WindowConfig window;
};

// Throws std::runtime_error naming the file (source_name), the key and the rule.
EstimatorConfig parseEstimatorConfig(const std::string& yaml_text, const std::string& source_name);
EstimatorConfig loadEstimatorConfig(const std::string& yaml_path);

}  // namespace canyon
