#pragma once
// How a long-running client stops: SIGINT or SIGTERM sets the stop signal, which the program's
// loop reads, so it can finish what it holds (drain, flush, print its counts) and exit 0.
#include <atomic>

namespace canyon {

// Installs the handlers for SIGINT and SIGTERM.
void installStopHandlers();

// The signal that asked the program to stop, 0 while none has.
const std::atomic<int>& stopSignal();

}  // namespace canyon
