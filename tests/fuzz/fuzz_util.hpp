// Shared pieces of the libFuzzer harnesses (docs/testing.md, "Fuzzing").
//
// Every harness is one function NR5G_FUZZ_TARGET(name) taking the raw
// input. In the fuzz build (NR5G_FUZZ=ON, clang) each becomes its own
// libFuzzer binary (LLVMFuzzerTestOneInput); in the normal build they are
// all linked into nr5g_fuzz_replay, which replays the committed corpora and
// crash inputs through the same functions without libFuzzer (a unit test).
//
// Most harnesses read their input as records, what a hostile writer can
// send on the bus: [tag: 1 byte][length: 2 bytes, little endian][length
// bytes], the bytes being one CDR sample (encapsulation header included)
// that the generated PubSubType's deserialize decodes, exactly as Fast DDS
// does before a reader's callback sees the sample.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "nr5g/dds/types.hpp"

namespace nr5g::fuzz {

using Target = std::function<int(const uint8_t*, std::size_t)>;
/// The harnesses linked into this binary, by name (the replay driver's table).
inline std::map<std::string, Target>& targets() {
  static std::map<std::string, Target> t;
  return t;
}
struct Register {
  Register(const char* name, Target t) { targets()[name] = std::move(t); }
};

/// A broken invariant: printed and abort() (libFuzzer saves the input as a crash).
[[noreturn]] inline void fail(const char* file, int line, const char* what) {
  std::fprintf(stderr, "nr5g fuzz invariant broken at %s:%d: %s\n", file, line, what);
  std::abort();
}
#define NR5G_FUZZ_REQUIRE(cond)                                 \
  do {                                                          \
    if (!(cond)) ::nr5g::fuzz::fail(__FILE__, __LINE__, #cond); \
  } while (0)

/// All of them finite.
template <class M>
bool finite(const M& m) {
  return m.allFinite();
}
inline bool finite(double v) { return std::isfinite(v); }

/// Record tags: one per wire type (the topic a sample came on) and one
/// control record. Every harness reads the same streams (tag % kTags) and
/// takes the topics its service subscribes, so one seed recorded from a
/// run serves them all.
enum Tag : uint8_t {
  kImu = 0,           ///< msg::ImuBatch (nr5g/imu)
  kOdom = 1,          ///< msg::WheelOdomBatch (nr5g/wheel_odom)
  kUeFix = 2,         ///< msg::UeFix
  kPoses = 3,         ///< msg::PoseEstimateBatch (nr5g/ue_pose, nr5g/localization)
  kRssiPose = 4,      ///< msg::RssiPose
  kCellInfo = 5,      ///< msg::CellInfo
  kPrs = 6,           ///< msg::PrsObservation
  kMeasurements = 7,  ///< msg::UeMeasurements
  kPru = 8,           ///< msg::PruCorrections
  kControl = 9,       ///< harness-specific: progress (close an epoch), a flush, ...
  kTags = 10
};

/// The records of an input: tag, then the sample's bytes.
class Records {
 public:
  Records(const uint8_t* data, std::size_t n) : p_(data), end_(data + n) {}
  bool next(uint8_t& tag, const uint8_t*& bytes, std::size_t& n) {
    if (end_ - p_ < 3) return false;
    tag = p_[0];
    std::size_t len = static_cast<std::size_t>(p_[1]) | (static_cast<std::size_t>(p_[2]) << 8);
    p_ += 3;
    if (len > static_cast<std::size_t>(end_ - p_)) len = static_cast<std::size_t>(end_ - p_);
    bytes = p_;
    n = len;
    p_ += len;
    return true;
  }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
};

/// Appends one record (the seed tool).
inline void append_record(std::string& out, uint8_t tag, const std::string& bytes) {
  if (bytes.size() > 0xffff) return;  // does not fit a record: left out
  out.push_back(static_cast<char>(tag));
  out.push_back(static_cast<char>(bytes.size() & 0xff));
  out.push_back(static_cast<char>((bytes.size() >> 8) & 0xff));
  out += bytes;
}

/// Decodes one CDR sample with the type support the DDS layer registers
/// (nr5g/dds/types.hpp). A payload larger than the type's bound is what
/// Fast DDS refuses before deserialising: refused here too. False when the
/// bytes do not decode.
template <class T>
bool decode(const uint8_t* bytes, std::size_t n, T& out) {
  static typename dds::TypeSupport<T>::PubSub type;
  if (n > type.m_typeSize) return false;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(n));
  if (n) std::memcpy(payload.data, bytes, n);
  payload.length = static_cast<uint32_t>(n);
  out = T();
  return type.deserialize(&payload, &out);
}

/// Serialises one sample as a writer would (the seed tool).
template <class T>
std::string encode(const T& m) {
  static typename dds::TypeSupport<T>::PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  T copy = m;
  if (!type.serialize(&copy, &payload)) return {};
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

/// What a service subscribes: one handler per topic (unset: not
/// subscribed), called for every record that decodes, in input order.
struct Bus {
  std::function<void(const msg::ImuBatch&)> imu;
  std::function<void(const msg::WheelOdomBatch&)> odom;
  std::function<void(const msg::UeFix&)> ue_fix;
  std::function<void(const msg::PoseEstimateBatch&)> poses;
  std::function<void(const msg::RssiPose&)> rssi_pose;
  std::function<void(const msg::CellInfo&)> cell_info;
  std::function<void(const msg::PrsObservation&)> prs;
  std::function<void(const msg::UeMeasurements&)> measurements;
  std::function<void(const msg::PruCorrections&)> pru;
  std::function<void(const uint8_t*, std::size_t)> control;
};

namespace detail {
template <class T>
void deliver(const std::function<void(const T&)>& f, const uint8_t* b, std::size_t n) {
  if (!f) return;
  thread_local T m;
  if (decode(b, n, m)) f(m);
}
}  // namespace detail

/// Plays the input's records onto `bus`.
inline void play(const uint8_t* data, std::size_t size, const Bus& bus) {
  Records records(data, size);
  uint8_t tag;
  const uint8_t* b;
  std::size_t n;
  while (records.next(tag, b, n)) {
    switch (tag % kTags) {
      case kImu:
        detail::deliver(bus.imu, b, n);
        break;
      case kOdom:
        detail::deliver(bus.odom, b, n);
        break;
      case kUeFix:
        detail::deliver(bus.ue_fix, b, n);
        break;
      case kPoses:
        detail::deliver(bus.poses, b, n);
        break;
      case kRssiPose:
        detail::deliver(bus.rssi_pose, b, n);
        break;
      case kCellInfo:
        detail::deliver(bus.cell_info, b, n);
        break;
      case kPrs:
        detail::deliver(bus.prs, b, n);
        break;
      case kMeasurements:
        detail::deliver(bus.measurements, b, n);
        break;
      case kPru:
        detail::deliver(bus.pru, b, n);
        break;
      default:
        if (bus.control) bus.control(b, n);
        break;
    }
  }
}

/// An int64 from up to 8 bytes (little endian; missing bytes are 0).
inline int64_t int64_of(const uint8_t* b, std::size_t n) {
  uint64_t v = 0;
  for (std::size_t i = 0; i < n && i < 8; ++i) v |= static_cast<uint64_t>(b[i]) << (8 * i);
  return static_cast<int64_t>(v);
}

}  // namespace nr5g::fuzz

#ifdef NR5G_FUZZ_LIBFUZZER
#define NR5G_FUZZ_TARGET(name)                                                   \
  static int nr5g_fuzz_##name(const uint8_t* data, std::size_t size);            \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) { \
    return nr5g_fuzz_##name(data, size);                                         \
  }                                                                              \
  static int nr5g_fuzz_##name(const uint8_t* data, std::size_t size)
#else
#define NR5G_FUZZ_TARGET(name)                                                            \
  static int nr5g_fuzz_##name(const uint8_t* data, std::size_t size);                     \
  static const ::nr5g::fuzz::Register nr5g_fuzz_register_##name(#name, nr5g_fuzz_##name); \
  static int nr5g_fuzz_##name(const uint8_t* data, std::size_t size)
#endif
