// The service side of a HoldQueue, shared by pose_fusion, factor_graph and
// rem_mapper: the wall-clock tick of the stall rule, and the end-of-run
// account of what went through early (docs/running.md, "Lockstep").
#pragma once

#include <mutex>
#include <string>
#include <utility>

#include "nr5g/common/hold_queue.hpp"
#include "nr5g/common/log.hpp"

namespace nr5g::time {

/// Wall time without hearing a held-for producer after which it is taken as
/// gone (HoldQueue::set_stall), as robot_sim's --stall default; every
/// process repeats its progress every 0.5 s (StatusPublisher's heartbeat).
inline constexpr double kHoldStallS = 3.0;

/// From the service's main loop (every few hundred ms): under `mutex` (the
/// callbacks' lock), lets the stall rule see the wall clock, logs a stall
/// of `producer` (with detail(), the service's own state, if given), and
/// calls release() for what it let go.
template <class T, class Release, class Detail>
void tick_hold(HoldQueue<T>& hold, std::mutex& mutex, const std::string& producer, Release&& release, Detail&& detail) {
  if (!hold.enabled()) return;
  std::lock_guard<std::mutex> lock(mutex);
  if (hold.tick(steady_now_ns())) {
    const std::string d = detail();
    spdlog::warn(
        "lockstep: nothing heard from {} for {:.0f} s at t = {:.3f} s: gone, no longer held until it is back "
        "({} held, {:.3f} .. {:.3f} s{}{})",
        producer, to_sec(hold.stall()), to_sec(hold.watermark()), hold.size(), to_sec(hold.oldest_held()),
        to_sec(hold.newest()), d.empty() ? "" : "; ", d);
  }
  release();
}

template <class T, class Release>
void tick_hold(HoldQueue<T>& hold, std::mutex& mutex, const std::string& producer, Release&& release) {
  tick_hold(hold, mutex, producer, std::forward<Release>(release), [] { return std::string(); });
}

/// At the end: how many `what` went through before `producer` had got
/// there (by the horizon or while it was gone), if any.
template <class T>
void log_hold_account(const HoldQueue<T>& hold, const std::string& what, const std::string& producer) {
  if (hold.released_by_horizon() || hold.released_by_stall())
    spdlog::info(
        "lockstep: {} {} released before {} got there ({:.2f} s of newer input), {} while it was gone "
        "({} stalls)",
        hold.released_by_horizon(), what, producer, to_sec(hold.horizon()), hold.released_by_stall(), hold.stalls());
}

}  // namespace nr5g::time
