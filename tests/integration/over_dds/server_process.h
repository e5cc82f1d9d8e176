#pragma once
// Starting and stopping the programs under test: canyon-server as a child process (its output in
// a log file; stop() sends SIGTERM and waits, bounded, for the exit code) and one-shot runs of
// other programs (canyon-replay) with a bounded wait. The child inherits CYCLONEDDS_URI, which the
// test main set to the bundled loopback-only config.
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace canyon::test {

class ServerProcess {
 public:
  // Runs CANYON_SERVER_EXE with --domain/--partition of `dds` plus `flags`.
  ServerProcess(const std::vector<std::string>& flags, const std::string& partition);
  ~ServerProcess();  // SIGKILL if it is still running
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  // SIGTERM, then wait up to `timeout` for the exit. Returns the exit code, or -1 when it had to
  // be killed or died from a signal.
  int stop(std::chrono::seconds timeout = std::chrono::seconds(30));
  std::string log() const;  // everything it wrote so far
  const std::string& logPath() const { return log_path_; }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::string log_path_;
};

struct ProcessResult {
  int exit_code = -1;  // -1: killed at the timeout or died from a signal
  std::string output;  // stdout and stderr
};

// Runs `program` with `args` to completion, bounded by `timeout` (then SIGKILL).
ProcessResult runProgram(const std::string& program, const std::vector<std::string>& args,
                         std::chrono::seconds timeout);

// A fresh directory under the system temp dir for this test process.
std::string scratchDirectory();

}  // namespace canyon::test
