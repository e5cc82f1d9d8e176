#include "server_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace canyon::test {
namespace {

pid_t spawn(const std::string& program, const std::vector<std::string>& args, const std::string& output) {
  std::vector<std::string> argv_strings{program};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + program + ": " + std::strerror(rc));
  return pid;
}

// Waits up to `timeout` for the child; returns its exit code, -1 after a signal, or -2 if it is
// still running.
int waitFor(pid_t pid, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (r < 0) return -1;
    if (std::chrono::steady_clock::now() >= deadline) return -2;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string scratchDirectory() {
  static std::atomic<int> counter{0};
  const auto dir = std::filesystem::temp_directory_path() /
                   ("canyon_it_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::create_directories(dir);
  return dir.string();
}

ServerProcess::ServerProcess(const std::vector<std::string>& flags, const std::string& partition) {
  log_path_ = scratchDirectory() + "/canyon-server.log";
  std::vector<std::string> args = flags;
  args.insert(args.end(), {"--partition", partition});
  // Debug by default: every diagnostic is logged, which is what a failing test wants to see.
  if (std::find(flags.begin(), flags.end(), "--log-level") == flags.end()) args.insert(args.end(), {"--log-level", "debug"});
  pid_ = spawn(CANYON_SERVER_EXE, args, log_path_);
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    waitFor(pid_, std::chrono::seconds(10));
  }
}

int ServerProcess::stop(std::chrono::seconds timeout) {
  if (pid_ <= 0) return -1;
  ::kill(pid_, SIGTERM);
  int code = waitFor(pid_, timeout);
  if (code == -2) {
    ::kill(pid_, SIGKILL);
    waitFor(pid_, std::chrono::seconds(10));
    code = -1;
  }
  pid_ = -1;
  return code;
}

std::string ServerProcess::log() const { return readAll(log_path_); }

ProcessResult runProgram(const std::string& program, const std::vector<std::string>& args,
                         std::chrono::seconds timeout) {
  const std::string output = scratchDirectory() + "/output.txt";
  const pid_t pid = spawn(program, args, output);
  ProcessResult result;
  result.exit_code = waitFor(pid, timeout);
  if (result.exit_code == -2) {
    ::kill(pid, SIGKILL);
    waitFor(pid, std::chrono::seconds(10));
    result.exit_code = -1;
  }
  result.output = readAll(output);
  return result;
}

}  // namespace canyon::test
