#include "clients/common/stop_signal.h"

#include <csignal>

namespace canyon {

namespace {
std::atomic<int> g_stop_signal{0};
extern "C" void onStopSignal(int signal) { g_stop_signal.store(signal); }
}  // namespace

void installStopHandlers() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

const std::atomic<int>& stopSignal() { return g_stop_signal; }

}  // namespace canyon
