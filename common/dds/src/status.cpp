#include "nr5g/dds/status.hpp"

#include <unistd.h>

#include <algorithm>

namespace nr5g::dds {

uint32_t process_key(const std::string& process) {
  uint32_t h = 2166136261u;
  for (unsigned char ch : process) {
    h ^= ch;
    h *= 16777619u;
  }
  return h;
}

StatusPublisher::StatusPublisher(Participant& participant, double period_s)
    : participant_(participant),
      period_s_(period_s),
      writer_(participant.writer<msg::ProcessStatus>(topic::kStatus)),
      start_wall_ns_(time::steady_now_ns()),
      last_publish_ns_(start_wall_ns_) {
  thread_ = std::thread([this] { run(); });
}

StatusPublisher::~StatusPublisher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    state_ = "stopping";
  }
  cv_.notify_all();
  thread_.join();
  publish_now();
  writer_->flush(0.5);
}

void StatusPublisher::set_state(const std::string& state, const std::string& note) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = state;
  note_ = note;
}

void StatusPublisher::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    cv_.wait_for(lock, std::chrono::duration<double>(period_s_));
    if (stop_) break;
    lock.unlock();
    publish_now();
    lock.lock();
  }
}

void StatusPublisher::publish_now() {
  msg::ProcessStatus s;
  const time::Ns now = time::steady_now_ns();
  const double period = std::max(1e-3, time::to_sec(now - last_publish_ns_));
  last_publish_ns_ = now;
  s.process_key(process_key(participant_.process_name()));
  s.header().stamp_ns(scenario_ns_.load(std::memory_order_relaxed));
  s.process(participant_.process_name().substr(0, 64));
  char host[64] = {0};
  gethostname(host, sizeof(host) - 1);
  s.host(host);
  s.pid(static_cast<uint32_t>(getpid()));
  s.wall_time_ns(time::system_now_ns());
  s.uptime_s(time::to_sec(now - start_wall_ns_));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s.state(state_.substr(0, 32));
    s.note(note_.substr(0, 128));
  }
  for (const auto& c : participant_.counters()) {
    if (c->topic() == topic::kStatus.name) continue;
    if (s.topics().size() >= msg::MAX_STATUS_TOPICS) break;
    const auto snap = c->snapshot(period);
    msg::TopicStatus t;
    t.topic(c->topic().substr(0, 64));
    t.is_writer(c->is_writer());
    t.samples(snap.samples);
    t.rate_hz(snap.rate_hz);
    t.lost(snap.lost);
    t.rejected(snap.rejected);
    t.deadline_missed(snap.deadline_missed);
    t.incompatible_qos(snap.incompatible_qos);
    t.matched(snap.matched);
    t.latency_p50_us(snap.latency_p50_us);
    t.latency_p99_us(snap.latency_p99_us);
    t.latency_max_us(snap.latency_max_us);
    s.topics().push_back(t);
  }
  writer_->write(s);
}

}  // namespace nr5g::dds
