// Harness guards: the input guards on their own, on any stamps and any
// announcements: StampGuard (what dds::InputGuard holds, used by every shell
// per sample) and CellGuard. Input: records [op][payload]: op even: a stamp
// (8 bytes) on stream op/2 % 4; op odd: an announcement of gNB (op/2 % 4)
// at a position (3 doubles) with a version (4 bytes). Invariants: an
// accepted stamp is >= 0 and newer than the stream's last accepted one; one
// accepted without a re-base lies within the stream's bound; the guard's
// clock never goes back; a refused or non-finite announcement leaves the
// known position as it was, a taken one becomes it.
#include <cstring>

#include "fuzz_util.hpp"
#include "nr5g/common/stamp_guard.hpp"
#include "nr5g/radio/cell_guard.hpp"

NR5G_FUZZ_TARGET(guards) {
  using namespace nr5g;
  time::StampGuard guard;
  time::StampGuard::StreamId ids[4];
  for (int i = 0; i < 4; ++i) ids[i] = guard.stream("s" + std::to_string(i));
  radio::CellGuard cells;
  std::map<uint32_t, Eigen::Vector3d> known;
  time::Ns clock = guard.clock();
  fuzz::Records records(data, size);
  uint8_t op;
  const uint8_t* b;
  std::size_t n;
  while (records.next(op, b, n)) {
    const int k = (op / 2) % 4;
    if (op % 2 == 0) {
      const auto s = ids[k];
      const time::Ns t = fuzz::int64_of(b, n);
      const time::Ns last = guard.last(s);
      const time::Ns bound = guard.bound(s);
      const auto v = guard.admit(s, t);
      if (time::accepted(v)) {
        NR5G_FUZZ_REQUIRE(t >= 0 && t > last && guard.last(s) == t);
        if (v == time::StampVerdict::Accepted) NR5G_FUZZ_REQUIRE(t <= bound);
      } else {
        NR5G_FUZZ_REQUIRE(guard.last(s) == last);
      }
      NR5G_FUZZ_REQUIRE(guard.clock() >= clock);
      clock = guard.clock();
    } else {
      double p[3] = {0, 0, 0};
      uint32_t version = 0;
      std::memcpy(p, b, std::min<std::size_t>(n, sizeof p));
      if (n > sizeof p) std::memcpy(&version, b + sizeof p, std::min<std::size_t>(n - sizeof p, sizeof version));
      const Eigen::Vector3d pos(p[0], p[1], p[2]);
      const auto c = cells.check(static_cast<uint32_t>(k), pos, version);
      if (!pos.allFinite()) NR5G_FUZZ_REQUIRE(!radio::taken(c.verdict));
      if (radio::taken(c.verdict)) known[k] = pos;
      // The known position (or none) decides the next verdict: same place = Repeat.
      if (known.count(k)) {
        const auto again = cells.check(static_cast<uint32_t>(k), known[k], 0);
        NR5G_FUZZ_REQUIRE(again.verdict == radio::CellVerdict::Repeat);
      }
    }
  }
  return 0;
}
