#pragma once
// Runs one plotting script (plots/*.py, matplotlib with the Agg backend) as a child process and
// checks that it made its PNG. A missing interpreter, a failing script or a missing or empty PNG
// is a PlotError saying which plot and why; a stale PNG from an earlier run is removed first, so
// it can never pass for a new one.
#include <stdexcept>
#include <string>
#include <vector>

namespace canyon {

class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PlotRunner {
  std::string python;      // interpreter (default: the one CMake found, Debian's /usr/bin/python3)
  std::string script_dir;  // where plot_*.py live (default: clients/eval/plots of the source tree)
};
PlotRunner defaultPlotRunner();

// Runs `python script_dir/script args...`; `png` is the file the script must write.
void runPlot(const PlotRunner& runner, const std::string& script, const std::vector<std::string>& args,
             const std::string& png);

}  // namespace canyon
