#include "nr5g/common/stamp_guard.hpp"

#include <algorithm>
#include <stdexcept>

namespace nr5g::time {

const char* to_string(StampVerdict v) {
  switch (v) {
    case StampVerdict::Accepted:
      return "accepted";
    case StampVerdict::Rebased:
      return "stamp_rebased";
    case StampVerdict::BeforeStart:
      return "stamp_before_start";
    case StampVerdict::Duplicate:
      return "stamp_duplicate";
    case StampVerdict::OutOfOrder:
      return "stamp_out_of_order";
    case StampVerdict::Future:
      return "stamp_future";
    case StampVerdict::kCount:
      break;
  }
  return "?";
}

StampGuard::StampGuard(StampGuardConfig cfg) : cfg_(cfg) {
  if (cfg_.max_lead_ns <= 0) throw std::invalid_argument("stamp guard: max_lead must be > 0");
  if (cfg_.confirm < 2) throw std::invalid_argument("stamp guard: confirm must be >= 2 (one sample never re-bases)");
  if (cfg_.quorum < 1) throw std::invalid_argument("stamp guard: quorum must be >= 1");
}

StampGuard::StreamId StampGuard::stream(const std::string& name) {
  for (std::size_t i = 0; i < streams_.size(); ++i)
    if (streams_[i].name == name) return i;
  streams_.push_back(Stream{});
  streams_.back().name = name;
  return streams_.size() - 1;
}

Ns StampGuard::bound(StreamId s) const {
  const Stream& st = streams_.at(s);
  const Ns ref = st.have ? std::max(st.last, clock_) : clock_;
  return ref > INT64_MAX - cfg_.max_lead_ns ? INT64_MAX : ref + cfg_.max_lead_ns;
}

StampVerdict StampGuard::admit(StreamId s, Ns t) {
  Stream& st = streams_.at(s);
  const StampVerdict v = verdict(st, s, t);
  ++st.counts[static_cast<std::size_t>(v)];
  if (accepted(v)) {
    st.have = true;
    st.last = t;
    st.run = 0;
    update_clock();
  }
  return v;
}

StampVerdict StampGuard::verdict(Stream& st, StreamId s, Ns t) {
  if (t < 0) return StampVerdict::BeforeStart;
  if (st.have && t == st.last) return StampVerdict::Duplicate;
  if (st.have && t < st.last) return StampVerdict::OutOfOrder;
  if (t <= bound(s)) return StampVerdict::Accepted;
  // Beyond the bound: one more of a run of consistent samples at a new time
  // base, or the start of a new run.
  if (st.run > 0 && t > st.run_last && t - st.run_last <= cfg_.max_lead_ns)
    ++st.run;
  else
    st.run = 1;
  st.run_last = t;
  if (st.run >= cfg_.confirm && seconded(s, t)) return StampVerdict::Rebased;
  return StampVerdict::Future;
}

bool StampGuard::seconded(StreamId s, Ns t) const {
  bool others = false;
  for (std::size_t i = 0; i < streams_.size(); ++i) {
    if (i == s) continue;
    const Stream& o = streams_[i];
    if (!o.have && o.run == 0) continue;
    others = true;
    if (o.have && o.last >= t - cfg_.max_lead_ns && o.last <= t + cfg_.max_lead_ns) return true;
    if (o.run > 0 && o.run_last >= t - cfg_.max_lead_ns && o.run_last <= t + cfg_.max_lead_ns) return true;
  }
  return !others;  // the process's only stream: its own run is all there is
}

void StampGuard::update_clock() {
  std::vector<Ns> lasts;
  lasts.reserve(streams_.size());
  for (const auto& st : streams_)
    if (st.have) lasts.push_back(st.last);
  if (lasts.empty()) return;
  const std::size_t q = std::min(cfg_.quorum, lasts.size());
  std::nth_element(lasts.begin(), lasts.begin() + static_cast<std::ptrdiff_t>(q - 1), lasts.end(), std::greater<>());
  clock_ = std::max(clock_, lasts[q - 1]);
}

}  // namespace nr5g::time
