// A netem-like impairment of one direction of a link, without sockets or DDS
// (nr5g_link_emulator applies one per direction; unit-tested on its own).
//
// Per packet: Bernoulli loss with probability `loss` (independent, like
// netem's `loss P` without correlation), else delivery at now + delay with
// delay = base + jitter term:
//   uniform (default, what netem does without a distribution table):
//     uniform in [base - jitter, base + jitter], clamped at 0;
//   normal (netem's `distribution normal`): mean base, sigma = jitter,
//     clamped at 0 (so not bounded by base +- jitter).
// Reordering: with `reorder` (netem's behaviour with jitter: every packet
// keeps its own delay, so a packet may overtake one sent before it) the
// delivery time is now + delay. Without it the link is FIFO, as a 5G bearer
// with in-order PDCP delivery is: a packet is never delivered before the one
// in front of it (delivery = max(now + delay, previous delivery)), so a late
// packet holds up those behind it.
//
// Reproducible: one std::mt19937_64 per direction (its output sequence is
// fixed by the standard), turned into doubles by hand (the standard
// distributions are not specified bit for bit), three draws per packet
// whatever the outcome, so the k-th packet's fate depends only on the seed
// and k.
#pragma once

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace nr5g::test {

enum class JitterDistribution { kUniform, kNormal };

struct ImpairmentConfig {
  int64_t delay_ns = 0;   // base one-way delay
  int64_t jitter_ns = 0;  // uniform: half-width; normal: sigma
  double loss = 0.0;      // drop probability per packet, [0, 1]
  JitterDistribution distribution = JitterDistribution::kUniform;
  bool reorder = true;
  uint64_t seed = 1;
};

/// Empty when the configuration is usable, else what is wrong.
std::string validate(const ImpairmentConfig& c);
/// "uniform" / "normal" -> distribution; false for anything else.
bool parse_distribution(const std::string& s, JitterDistribution& d);

struct Verdict {
  bool drop = false;
  int64_t delay_ns = 0;       // the sampled delay (0 when dropped)
  int64_t deliver_at_ns = 0;  // when to send it on (FIFO: may exceed now + delay_ns)
};

class LinkImpairment {
 public:
  explicit LinkImpairment(const ImpairmentConfig& c);
  /// The fate of a packet that arrived at `now_ns` (any monotonic clock).
  Verdict on_packet(int64_t now_ns);
  const ImpairmentConfig& config() const { return config_; }

 private:
  double uniform01();  // [0, 1), 53 bits
  ImpairmentConfig config_;
  std::mt19937_64 rng_;
  int64_t last_deliver_at_ns_ = INT64_MIN;
};

/// Packets waiting for their delivery time, earliest first; equal times
/// leave in arrival order (so a FIFO link stays FIFO).
template <class T>
class DelayLine {
 public:
  void push(int64_t deliver_at_ns, T item) {
    heap_.push_back(Entry{deliver_at_ns, seq_++, std::move(item)});
    std::push_heap(heap_.begin(), heap_.end(), Later{});
  }
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  /// Delivery time of the next packet; only when !empty().
  int64_t next_ns() const { return heap_.front().at_ns; }
  /// Moves every packet due at `now_ns` into `out` (in delivery order) as
  /// {delivery time, packet}.
  void pop_due(int64_t now_ns, std::vector<std::pair<int64_t, T>>& out) {
    // A heap by hand rather than std::priority_queue: its top() is const,
    // which would copy every payload on the way out.
    while (!heap_.empty() && heap_.front().at_ns <= now_ns) {
      std::pop_heap(heap_.begin(), heap_.end(), Later{});
      out.emplace_back(heap_.back().at_ns, std::move(heap_.back().item));
      heap_.pop_back();
    }
  }

 private:
  struct Entry {
    int64_t at_ns;
    uint64_t seq;
    T item;
  };
  struct Later {  // max-heap of "later": the front is the earliest
    bool operator()(const Entry& a, const Entry& b) const {
      return a.at_ns != b.at_ns ? a.at_ns > b.at_ns : a.seq > b.seq;
    }
  };
  std::vector<Entry> heap_;
  uint64_t seq_ = 0;
};

}  // namespace nr5g::test
