#include "nr5g/common/log.hpp"

#include <stdexcept>

namespace nr5g::log {

void init(const std::string& process, const std::string& level) {
  const auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off")
    throw std::invalid_argument("log level '" + level +
                                "' is not one of trace, debug, info, warn, error, critical, off");
  spdlog::set_pattern("[%H:%M:%S.%e] [" + process + "] [%^%l%$] %v");
  spdlog::set_level(lvl);
}

bool RateLimiter::allow(uint64_t& suppressed) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (first_ || now - last_ >= period_) {
    first_ = false;
    last_ = now;
    suppressed = suppressed_;
    suppressed_ = 0;
    return true;
  }
  ++suppressed_;
  return false;
}

}  // namespace nr5g::log
