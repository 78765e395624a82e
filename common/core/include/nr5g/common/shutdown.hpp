// Orderly stop on SIGINT / SIGTERM: the handler only sets a flag; the main
// thread waits on it, then flushes writers and writes its files.
#pragma once

#include <chrono>

namespace nr5g {

void install_shutdown_handlers();
bool shutdown_requested();
void request_shutdown();
/// Blocks until shutdown is requested or `timeout` passes; true if requested.
bool wait_for_shutdown(std::chrono::milliseconds timeout);

}  // namespace nr5g
