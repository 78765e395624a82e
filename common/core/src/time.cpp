#include "nr5g/common/time.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace nr5g::time {

Ns from_sec(double s) { return static_cast<Ns>(std::llround(s * 1e9)); }

Ns steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

Ns system_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Pacer::Pacer(double rate_factor, Ns quantum) : rate_(rate_factor), quantum_(quantum) {
  if (!(rate_factor >= 0.0) || !std::isfinite(rate_factor))
    throw std::invalid_argument("rate factor must be >= 0 (0 = as fast as possible)");
  if (quantum < 0) throw std::invalid_argument("pacer quantum must be >= 0");
}

void Pacer::start(Ns t0) {
  t0_ = t0;
  wall0_ = steady_now_ns();
}

Ns Pacer::release_ns(Ns t) const {
  Ns due = static_cast<Ns>(static_cast<double>(t - t0_) / rate_);
  if (quantum_ > 0) due = (due + quantum_ - 1) / quantum_ * quantum_;  // end of its quantum
  return due + wall0_;
}

void Pacer::wait_until(Ns t) {
  if (rate_ <= 0.0) return;
  const Ns due = release_ns(t);
  const Ns now = steady_now_ns();
  if (due > now) std::this_thread::sleep_for(std::chrono::nanoseconds(due - now));
}

bool Pacer::ready(Ns t) const { return rate_ <= 0.0 || release_ns(t) <= steady_now_ns(); }

double Pacer::lag_s(Ns t) const {
  if (rate_ <= 0.0) return 0.0;
  const Ns due = wall0_ + static_cast<Ns>(static_cast<double>(t - t0_) / rate_);
  const Ns late = steady_now_ns() - due;
  return late > 0 ? to_sec(late) : 0.0;
}

}  // namespace nr5g::time
