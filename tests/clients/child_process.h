#pragma once
// ChildProcess: runs a program of this build (posix_spawn) with its stdout and stderr in files,
// so tests can drive canyon-ctl, canyon-record and the server as users do. Every wait is bounded;
// a child still running when the object goes is killed.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace canyon::test {

class ChildProcess {
 public:
  // Starts `program` with `args`; output goes to <log_prefix>.out / <log_prefix>.err.
  ChildProcess(const std::string& program, const std::vector<std::string>& args, const std::string& log_prefix);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Exit status once the child ended within `timeout` (128 + signal when killed by one).
  std::optional<int> wait(std::chrono::milliseconds timeout);
  void signal(int sig);
  bool running();
  std::string out() const;  // what it printed so far
  std::string err() const;

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string out_path_, err_path_;
};

// Runs to the end (at most `timeout`); fails the calling test when it does not end.
struct RunResult {
  int status = -1;
  std::string out, err;
};
RunResult run(const std::string& program, const std::vector<std::string>& args, const std::string& log_prefix,
              std::chrono::milliseconds timeout = std::chrono::seconds(30));

// A fresh, empty directory under the build's test work directory.
std::string freshDirectory(const std::string& name);
// The whole file ("" when it cannot be read).
std::string readFile(const std::string& path);
// $CANYON_CLIENT_TEST_DOMAIN or 71.
int clientTestDomain();

}  // namespace canyon::test
