// The IMU samples the smoother still needs: from one at or before the
// newest keyframe on, for the next keyframe's preintegration and for
// re-propagating the 200 Hz output after each solve. Before the first
// keyframe it only bounds itself (the start-up filter has the samples).
#pragma once

#include <cstddef>
#include <deque>

#include "nr5g/common/time.hpp"
#include "nr5g/nav/samples.hpp"

namespace nr5g::factor_graph {

class ImuBuffer {
 public:
  void push(const nav::ImuSample& imu) { buf_.push_back(imu); }
  /// Keeps the newest n samples.
  void keep_newest(std::size_t n) {
    while (buf_.size() > n) buf_.pop_front();
  }
  /// Drops the samples no longer needed once t is the newest keyframe (keeps one at or before it).
  void drop_before(time::Ns t) {
    while (buf_.size() > 2 && buf_[1].stamp_ns <= t) buf_.pop_front();
  }
  /// Linear interpolation between the buffered samples around t (held at the ends).
  nav::ImuSample at(time::Ns t) const;

  std::deque<nav::ImuSample>::const_iterator begin() const { return buf_.begin(); }
  std::deque<nav::ImuSample>::const_iterator end() const { return buf_.end(); }

 private:
  std::deque<nav::ImuSample> buf_;
};

}  // namespace nr5g::factor_graph
