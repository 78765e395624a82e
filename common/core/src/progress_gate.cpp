#include "nr5g/common/progress_gate.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace nr5g::time {

ProgressGate::ProgressGate(std::vector<std::string> processes, Ns lead, Ns stall) : lead_(lead), stall_(stall) {
  if (lead <= 0) throw std::invalid_argument("lockstep lead must be > 0 s");
  if (stall <= 0) throw std::invalid_argument("lockstep stall time must be > 0 s");
  for (auto& p : processes) {
    if (p.empty()) throw std::invalid_argument("lockstep: empty process name");
    procs_[p];
  }
}

bool ProgressGate::report(const std::string& process, Ns t, Ns wall_now, std::vector<std::string> inputs,
                          std::vector<uint32_t> matched) {
  auto it = procs_.find(process);
  if (it == procs_.end()) return false;
  Proc& p = it->second;
  if (t < 0 && p.reported && p.t >= 0) {  // ready again after real progress: a restart
    p.rejoining = true;
    ++rejoins_;
  }
  // A restarted process reports from where its new input starts; an older
  // stamp than before is taken as it comes (it is that process's truth).
  if (!p.reported || t != p.t) p.moved_wall = wall_now;
  p.heard_wall = wall_now;
  p.idle = false;  // heard: alive, waited for again
  p.reported = true;
  p.t = t;
  if (!inputs.empty()) {
    p.inputs = std::move(inputs);
    p.matched = std::move(matched);
  }
  return true;
}

std::string ProgressGate::not_matching(const std::string& topic) const {
  std::string out;
  for (const auto& [n, p] : procs_) {
    const auto it = std::find(p.inputs.begin(), p.inputs.end(), topic);
    if (it == p.inputs.end()) continue;
    const auto i = static_cast<std::size_t>(it - p.inputs.begin());
    if (i < p.matched.size() && p.matched[i] == 0) out += (out.empty() ? "" : ",") + n;
  }
  return out;
}

std::size_t ProgressGate::readers_of(const std::string& topic) const {
  return static_cast<std::size_t>(std::count_if(procs_.begin(), procs_.end(), [&](const auto& kv) {
    const auto& in = kv.second.inputs;
    return std::find(in.begin(), in.end(), topic) != in.end();
  }));
}

bool ProgressGate::open(Ns t, Ns wall_now) {
  bool ok = true;
  for (auto& [name, p] : procs_) {
    if (p.rejoining && p.t >= t - lead_) p.rejoining = false;  // caught up: paced again
    if (!holds(p, t)) continue;
    if (p.reported && wall_now - p.heard_wall > stall_) {
      p.idle = true;
      ++p.stalls;
      ++stalls_;
      continue;
    }
    ok = false;
  }
  return ok;
}

bool ProgressGate::all_reported() const {
  return std::all_of(procs_.begin(), procs_.end(), [](const auto& kv) { return kv.second.reported; });
}

std::string ProgressGate::holder(Ns t) const {
  const Proc* worst = nullptr;
  std::string name;
  for (const auto& [n, p] : procs_)
    if (holds(p, t) && (!worst || p.t < worst->t)) {
      worst = &p;
      name = n;
    }
  return name;
}

Ns ProgressGate::unmoved_for(const std::string& process, Ns wall_now) const {
  const auto it = procs_.find(process);
  return it == procs_.end() || !it->second.reported ? 0 : wall_now - it->second.moved_wall;
}

std::string ProgressGate::missing() const {
  std::string out;
  for (const auto& [n, p] : procs_)
    if (!p.reported) out += (out.empty() ? "" : ",") + n;
  return out;
}

Ns ProgressGate::slowest() const {
  Ns m = std::numeric_limits<Ns>::max();
  for (const auto& [n, p] : procs_) m = std::min(m, p.t);
  return m;
}

std::string ProgressGate::stall_summary() const {
  std::string out;
  for (const auto& [n, p] : procs_)
    if (p.stalls) out += (out.empty() ? "" : " ") + n + "=" + std::to_string(p.stalls);
  return out.empty() ? "none" : out;
}

std::string ProgressGate::progress_summary() const {
  std::string out;
  char buf[32];
  for (const auto& [n, p] : procs_) {
    if (!p.reported)
      std::snprintf(buf, sizeof buf, "none");
    else
      std::snprintf(buf, sizeof buf, "%.3f", to_sec(p.t));
    out += (out.empty() ? "" : " ") + n + "=" + buf + (p.idle ? "(gone)" : p.rejoining ? "(rejoining)" : "");
  }
  return out;
}

}  // namespace nr5g::time
