#include "nr5g/evaluator/stream_stats.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "write_file.hpp"

namespace nr5g::eval {

StreamStats::StreamStats(bool latency, std::string recorded_as, bool pose_flags)
    : latency_(latency), recorded_as_(std::move(recorded_as)), pose_flags_(pose_flags) {
  // About 10 min at 200 Hz before the first reallocation.
  if (latency_) latency_ms_.reserve(1u << 17);
}

void StreamStats::add_from(uint64_t writer, uint64_t seq, time::Ns stamp_ns, time::Ns source_wall_ns,
                           time::Ns receive_wall_ns) {
  if (samples_ == 0) {
    first_ns_ = min_ns_ = max_ns_ = stamp_ns;
  } else {
    if (stamp_ns <= last_ns_) ++stamp_ooo_;
    min_ns_ = std::min(min_ns_, stamp_ns);
    max_ns_ = std::max(max_ns_, stamp_ns);
  }
  // A writer's first sample starts its sequence (what came before it is
  // a late join, counted by the readers' nr5g/status); after a reordered
  // (older) sample, gaps count from the newest seq seen.
  const auto [it, first] = last_seq_.try_emplace(writer, seq);
  if (!first) {
    uint64_t& last = it->second;
    if (seq > last + 1) seq_gaps_ += seq - last - 1;
    if (seq <= last) ++seq_ooo_;
    if (seq > last) last = seq;
  }
  last_ns_ = stamp_ns;
  ++samples_;
  if (latency_) latency_ms_.push_back(static_cast<float>(static_cast<double>(receive_wall_ns - source_wall_ns) * 1e-6));
}

void StreamStats::add_flags(uint32_t flags) {
  if (flags == 0) return;  // the common case
  ++flagged_;
  for (std::size_t k = 0; k < flag_counts_.size(); ++k)
    if (flags & (1u << k)) ++flag_counts_[k];
}

namespace {

std::vector<float> sorted(std::vector<float> v) {
  std::sort(v.begin(), v.end());
  return v;
}

/// Nearest rank: the smallest value with at least p of the samples at or below it (v sorted, not empty).
double nearest_rank(const std::vector<float>& v, double p) {
  const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
  return static_cast<double>(v[std::min(v.size() - 1, k > 0 ? k - 1 : 0)]);
}

}  // namespace

void StreamStats::add_behind_imu(double s) { behind_s_.push_back(static_cast<float>(s)); }

StreamStats::Behind StreamStats::behind_imu() const {
  Behind b;
  b.samples = behind_s_.size();
  if (behind_s_.empty()) return b;
  const std::vector<float> v = sorted(behind_s_);
  b.p50_s = nearest_rank(v, 0.50);
  b.max_s = static_cast<double>(v.back());
  return b;
}

double StreamStats::rate_hz() const {
  const double span = time::to_sec(max_ns_ - min_ns_);
  return samples_ >= 2 && span > 0 ? static_cast<double>(samples_ - 1) / span : 0.0;
}

StreamStats::Latency StreamStats::latency() const {
  Latency l;
  l.samples = latency_ms_.size();
  if (latency_ms_.empty()) return l;
  const std::vector<float> v = sorted(latency_ms_);
  l.p50_ms = nearest_rank(v, 0.50);
  l.p99_ms = nearest_rank(v, 0.99);
  l.max_ms = static_cast<double>(v.back());
  double sum = 0.0;
  for (float x : v) sum += static_cast<double>(x);
  l.mean_ms = sum / static_cast<double>(v.size());
  return l;
}

std::string streams_json(const std::map<std::string, StreamStats>& topics, const StreamsContext& ctx) {
  nlohmann::ordered_json j;
  j["schema"] = "nr5g-sam/streams/1";
  j["scenario"] = ctx.scenario;
  j["profile"] = ctx.profile;
  j["wall_duration_s"] = ctx.wall_duration_s;
  j["notes"] =
      "rates in scenario time from header.stamp_ns; seq_gaps = samples lost between consecutive "
      "header.seq of the topic's writer; latency = receive wall time - writer's DDS source timestamp";
  j["dds_lost"] = nlohmann::ordered_json::object();
  for (const auto& [process, lost] : ctx.dds_lost)
    for (const auto& [topic, n] : lost) j["dds_lost"][process][topic] = n;
  j["dds_joined_late"] = nlohmann::ordered_json::object();
  for (const auto& [process, late] : ctx.dds_joined_late)
    for (const auto& [topic, n] : late) j["dds_joined_late"][process][topic] = n;
  j["restarted"] = ctx.restarted;
  auto& t = j["topics"];
  t = nlohmann::ordered_json::object();
  for (const auto& [name, s] : topics) {
    nlohmann::ordered_json o;
    o["samples"] = s.samples();
    o["recorded_as"] = s.recorded_as().empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(s.recorded_as());
    o["first_stamp_s"] = time::to_sec(s.first_stamp_ns());
    o["last_stamp_s"] = time::to_sec(s.last_stamp_ns());
    o["rate_hz"] = s.rate_hz();
    o["seq_gaps"] = s.seq_gaps();
    o["seq_out_of_order"] = s.seq_out_of_order();
    o["stamp_out_of_order"] = s.stamp_out_of_order();
    o["writers"] = s.writers();
    o["refused_not_stack"] = s.refused_not_stack();
    o["refused_non_finite"] = s.refused_non_finite();
    o["refused_stamp"] = s.refused_stamp();
    if (s.keeps_latency()) {
      const auto l = s.latency();
      o["latency_ms"] = {
          {"samples", l.samples}, {"p50", l.p50_ms}, {"p99", l.p99_ms}, {"max", l.max_ms}, {"mean", l.mean_ms}};
    }
    if (const auto b = s.behind_imu(); b.samples > 0)
      o["behind_imu_s"] = {{"samples", b.samples}, {"p50", b.p50_s}, {"max", b.max_s}};
    if (s.counts_flags()) {
      nlohmann::ordered_json f;
      f["any"] = s.flagged();
      uint32_t named = 0;
      for (const auto& b : kPoseFlagBits) {
        named |= 1u << b.bit;
        f[b.name] = s.flag_count(b.bit);
      }
      for (int k = 0; k < 32; ++k)
        if (!(named & (1u << k)) && s.flag_count(k) > 0) f["bit" + std::to_string(k)] = s.flag_count(k);
      o["flags"] = std::move(f);
    }
    t[name] = std::move(o);
  }
  return j.dump(2) + "\n";
}

void write_streams_json(const std::string& path, const std::map<std::string, StreamStats>& topics,
                        const StreamsContext& ctx) {
  detail::write_file_atomic(path, streams_json(topics, ctx));
}

}  // namespace nr5g::eval
