#include "clients/eval/plot_runner.h"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

extern char** environ;

namespace canyon {

PlotRunner defaultPlotRunner() { return {CANYON_PLOT_PYTHON, CANYON_PLOT_SCRIPT_DIR}; }

void runPlot(const PlotRunner& runner, const std::string& script, const std::vector<std::string>& args,
             const std::string& png) {
  namespace fs = std::filesystem;
  const std::string script_path = (fs::path(runner.script_dir) / script).string();
  if (!fs::is_regular_file(script_path))
    throw PlotError(fmt::format("{}: plotting script not found (--plot-scripts names their directory)", script_path));
  std::error_code ec;
  fs::remove(png, ec);
  if (fs::exists(png)) throw PlotError(fmt::format("{}: cannot replace the old plot", png));

  std::vector<std::string> argv_text = {runner.python, script_path};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);

  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, runner.python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (spawned != 0)
    throw PlotError(fmt::format("{}: cannot start {} ({}); --python names another interpreter", png, runner.python,
                                std::strerror(spawned)));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw PlotError(fmt::format("{}: lost the plotting process ({})", png, std::strerror(errno)));
  }
  if (WIFSIGNALED(status))
    throw PlotError(fmt::format("{}: {} was killed by signal {}", png, script, WTERMSIG(status)));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw PlotError(fmt::format("{}: {} failed with exit status {} (its message is above)", png, script,
                                WEXITSTATUS(status)));
  if (!fs::is_regular_file(png) || fs::file_size(png, ec) == 0)
    throw PlotError(fmt::format("{}: {} exited without writing the plot", png, script));
}

}  // namespace canyon
