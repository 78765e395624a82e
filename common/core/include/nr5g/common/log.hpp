// Logging: spdlog with the process name in every line, and a rate limiter for
// messages that could otherwise flood (rejected samples, mismatches).
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

#include <spdlog/spdlog.h>

namespace nr5g::log {

/// Sets the default logger's pattern and level ("trace".."off"); throws
/// std::invalid_argument naming the level when it is unknown.
void init(const std::string& process, const std::string& level = "info");

/// Allows one message per `period` per limiter; counts what it suppressed so
/// the next allowed message can say "(N similar suppressed)".
class RateLimiter {
 public:
  explicit RateLimiter(std::chrono::milliseconds period = std::chrono::milliseconds(1000)) : period_(period) {}
  /// True when a message may be logged now; `suppressed` receives the number
  /// of messages dropped since the last allowed one.
  bool allow(uint64_t& suppressed);

 private:
  std::mutex mutex_;
  std::chrono::milliseconds period_;
  std::chrono::steady_clock::time_point last_{};
  bool first_ = true;
  uint64_t suppressed_ = 0;
};

}  // namespace nr5g::log
