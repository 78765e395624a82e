// nr5g/status publisher: once per wall second, every endpoint's counters of
// this process (rates, matches, lost, rejected, deadline misses, QoS
// mismatches, latency percentiles) plus the process state.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "nr5g/dds/participant.hpp"

namespace nr5g::dds {

/// FNV-1a of the process name: the ProcessStatus key.
uint32_t process_key(const std::string& process);

class StatusPublisher {
 public:
  explicit StatusPublisher(Participant& participant, double period_s = 1.0);
  ~StatusPublisher();
  StatusPublisher(const StatusPublisher&) = delete;
  StatusPublisher& operator=(const StatusPublisher&) = delete;

  void set_state(const std::string& state, const std::string& note = "");
  /// The latest scenario time the process has seen (header stamp of status).
  void set_scenario_time(time::Ns t) { scenario_ns_.store(t, std::memory_order_relaxed); }
  /// Publishes one status sample now (also done by the timer thread).
  void publish_now();

 private:
  void run();
  Participant& participant_;
  double period_s_;
  std::unique_ptr<Writer<msg::ProcessStatus>> writer_;
  std::atomic<time::Ns> scenario_ns_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::string state_ = "starting";
  std::string note_;
  time::Ns start_wall_ns_;
  time::Ns last_publish_ns_;
  std::thread thread_;
};

}  // namespace nr5g::dds
