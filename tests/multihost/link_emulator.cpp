// nr5g_link_emulator (test helper): a two-port layer-2 bridge in user space
// that delays, jitters and drops frames like `tc qdisc ... netem` (which this
// kernel may lack: sch_netem is a module of its own). Every Ethernet frame
// that arrives on one interface leaves on the other, both ways, after the
// impairment of link_impairment.hpp decided its fate (one independent,
// seeded model per direction). Runs until SIGINT/SIGTERM, then prints one
// line per direction and a total:
//   link_emulator A->B received N forwarded N dropped N overflow N send_errors N tap_drops N
//     sampled_delay_ms mean M min M max M actual_delay_ms mean M max M late_ms mean M max M
// `actual` is send time minus receive time (what the frames really saw,
// this process's scheduling included), `late` how far after its delivery
// time a frame left (run it with --realtime on a busy machine: at normal
// priority the scheduler, not the model, decides when a frame leaves).
// Meant for two veth ends without addresses inside a
// namespace of their own (tests/support/netns.hpp, NetnsLink); see
// docs/deploy.md, "Impaired link".
//
// Sockets: AF_PACKET raw, bound to one interface each, promiscuous (the
// frames are addressed to the hosts behind the bridge, not to us).
// PACKET_IGNORE_OUTGOING keeps a socket from reading back the frames we
// write to its interface (plus a check of PACKET_OUTGOING, should the option
// be refused). PACKET_VNET_HDR passes each frame's checksum-offload state
// across: a veth hands over UDP packets whose checksum is still to be filled
// in (CHECKSUM_PARTIAL); written out as plain bytes, the receiver would
// drop them as corrupt.
#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <poll.h>
#include <sched.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "link_impairment.hpp"

namespace {

using nr5g::test::DelayLine;
using nr5g::test::ImpairmentConfig;
using nr5g::test::LinkImpairment;

int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// struct virtio_net_hdr (linux/virtio_net.h, which does not compile as C++:
// a member is called `class`): what PACKET_VNET_HDR puts before each frame.
// We only pass it on unchanged; its size is all that matters here.
struct VnetHdr {
  uint8_t flags, gso_type;
  uint16_t hdr_len, gso_size, csum_start, csum_offset;
};
static_assert(sizeof(VnetHdr) == 10, "virtio_net_hdr is 10 bytes");

struct Frame {
  std::vector<uint8_t> bytes;  // virtio_net_hdr + Ethernet frame
  int64_t received_ns = 0;
};

struct DirectionStats {
  uint64_t received = 0, forwarded = 0, dropped = 0, overflow = 0, send_errors = 0;
  double sampled_sum_ms = 0, sampled_min_ms = 1e300, sampled_max_ms = 0;
  double actual_sum_ms = 0, actual_max_ms = 0;
  double late_sum_ms = 0, late_max_ms = 0;
};

struct Port {
  std::string name;
  int fd = -1;
};

/// One AF_PACKET socket on `ifname`; empty string on success, else why not.
std::string open_port(Port& p, int rcvbuf_bytes) {
  const unsigned index = if_nametoindex(p.name.c_str());
  if (index == 0) return "no interface " + p.name + ": " + std::strerror(errno);
  p.fd = socket(AF_PACKET, SOCK_RAW | SOCK_CLOEXEC, htons(ETH_P_ALL));
  if (p.fd < 0) return std::string("socket(AF_PACKET): ") + std::strerror(errno) + " (needs CAP_NET_RAW)";
  const int one = 1;
  // Before bind: the header must be on every frame from the first one on.
  if (setsockopt(p.fd, SOL_PACKET, PACKET_VNET_HDR, &one, sizeof one) != 0)
    return std::string("PACKET_VNET_HDR: ") + std::strerror(errno);
  if (setsockopt(p.fd, SOL_PACKET, PACKET_IGNORE_OUTGOING, &one, sizeof one) != 0)
    std::fprintf(stderr, "link_emulator: PACKET_IGNORE_OUTGOING refused (%s): filtering PACKET_OUTGOING instead\n",
                 std::strerror(errno));
  // A burst (a reliable writer repairing after a loss) must not overflow the
  // tap: the kernel would drop frames we never saw (counted as tap_drops).
  if (setsockopt(p.fd, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf_bytes, sizeof rcvbuf_bytes) != 0)
    setsockopt(p.fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes, sizeof rcvbuf_bytes);
  sockaddr_ll addr{};
  addr.sll_family = AF_PACKET;
  addr.sll_protocol = htons(ETH_P_ALL);
  addr.sll_ifindex = static_cast<int>(index);
  if (bind(p.fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
    return "bind " + p.name + ": " + std::strerror(errno);
  packet_mreq mr{};
  mr.mr_ifindex = static_cast<int>(index);
  mr.mr_type = PACKET_MR_PROMISC;
  if (setsockopt(p.fd, SOL_PACKET, PACKET_ADD_MEMBERSHIP, &mr, sizeof mr) != 0)
    return "promiscuous " + p.name + ": " + std::strerror(errno);
  return "";
}

/// Frames the kernel dropped because our receive buffer was full.
unsigned tap_drops(int fd) {
  tpacket_stats st{};
  socklen_t len = sizeof st;
  if (getsockopt(fd, SOL_PACKET, PACKET_STATISTICS, &st, &len) != 0) return 0;
  return st.tp_drops;  // reading resets the kernel's counters: read once, at the end
}

void print_stats(const char* label, const DirectionStats& s, unsigned drops) {
  const double fwd = static_cast<double>(std::max<uint64_t>(1, s.forwarded));
  std::printf(
      "link_emulator %s received %llu forwarded %llu dropped %llu overflow %llu send_errors %llu tap_drops %u "
      "sampled_delay_ms mean %.3f min %.3f max %.3f actual_delay_ms mean %.3f max %.3f late_ms mean %.3f max %.3f\n",
      label, static_cast<unsigned long long>(s.received), static_cast<unsigned long long>(s.forwarded),
      static_cast<unsigned long long>(s.dropped), static_cast<unsigned long long>(s.overflow),
      static_cast<unsigned long long>(s.send_errors), drops, s.sampled_sum_ms / fwd,
      s.forwarded ? s.sampled_min_ms : 0.0, s.sampled_max_ms, s.actual_sum_ms / fwd, s.actual_max_ms,
      s.late_sum_ms / fwd, s.late_max_ms);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "nr5g_link_emulator: bridge two interfaces at layer 2 with netem-like delay, jitter and loss "
      "(test helper; root)",
      "nr5g_link_emulator");
  Port a, b;
  double delay_ms = 0, jitter_ms = 0, loss_pct = 0;
  std::string distribution = "uniform";
  bool no_reorder = false;
  uint64_t seed = 1;
  std::size_t limit = 10000;
  int realtime = 0;
  app.add_option("--a", a.name, "first interface (e.g. the robot side)")->required();
  app.add_option("--b", b.name, "second interface (e.g. the MEC side)")->required();
  app.add_option("--delay-ms", delay_ms, "base one-way delay, both directions")->capture_default_str();
  app.add_option("--jitter-ms", jitter_ms, "uniform: delay in [delay - jitter, delay + jitter]; normal: sigma")
      ->capture_default_str();
  app.add_option("--loss-pct", loss_pct, "independent (Bernoulli) loss per frame, percent")->capture_default_str();
  app.add_option("--distribution", distribution, "jitter distribution: uniform (netem's default) | normal")
      ->capture_default_str();
  app.add_flag("--no-reorder", no_reorder,
               "FIFO link: a frame never overtakes the one before it (netem reorders with jitter; a 5G bearer "
               "with in-order delivery does not)");
  app.add_option("--seed", seed, "seed of direction a->b (b->a uses a seed derived from it)")->capture_default_str();
  app.add_option("--limit", limit,
                 "frames waiting per direction before tail drop (netem's limit; its default of 1000 overflowed in "
                 "bursts of the two-host stack at 20 ms)")
      ->capture_default_str();
  app.add_option("--realtime", realtime,
                 "SCHED_FIFO priority (1-99; 0: normal scheduling). netem runs in the kernel; in user space, on a "
                 "machine busy with the stacks, a frame would otherwise leave whenever the scheduler lets us run")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  ImpairmentConfig cfg;
  cfg.delay_ns = std::llround(delay_ms * 1e6);
  cfg.jitter_ns = std::llround(jitter_ms * 1e6);
  cfg.loss = loss_pct / 100.0;
  cfg.reorder = !no_reorder;
  cfg.seed = seed;
  if (!nr5g::test::parse_distribution(distribution, cfg.distribution)) {
    std::fprintf(stderr, "link_emulator: unknown distribution '%s' (uniform | normal)\n", distribution.c_str());
    return 2;
  }
  if (const std::string err = nr5g::test::validate(cfg); !err.empty()) {
    std::fprintf(stderr, "link_emulator: %s\n", err.c_str());
    return 2;
  }
  ImpairmentConfig cfg_ba = cfg;
  cfg_ba.seed = seed + 0x9E3779B97F4A7C15ull;  // another stream, still fixed by --seed
  LinkImpairment model[2] = {LinkImpairment(cfg), LinkImpairment(cfg_ba)};

  // Signals through a descriptor: the loop sleeps in ppoll() until the next
  // frame is due, a frame arrives or we are told to stop.
  sigset_t mask;
  sigemptyset(&mask);
  sigaddset(&mask, SIGINT);
  sigaddset(&mask, SIGTERM);
  sigprocmask(SIG_BLOCK, &mask, nullptr);
  const int sig_fd = signalfd(-1, &mask, SFD_CLOEXEC);
  if (sig_fd < 0) {
    std::perror("link_emulator: signalfd");
    return 1;
  }
  if (realtime > 0) {
    sched_param sp{};
    sp.sched_priority = realtime;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
      std::fprintf(stderr, "link_emulator: SCHED_FIFO %d refused (%s)\n", realtime, std::strerror(errno));
      return 1;
    }
  }
  for (Port* p : {&a, &b}) {
    if (const std::string err = open_port(*p, 4 << 20); !err.empty()) {
      std::fprintf(stderr, "link_emulator: %s\n", err.c_str());
      return 1;
    }
  }
  const Port* port[2] = {&a, &b};
  const std::string label[2] = {a.name + "->" + b.name, b.name + "->" + a.name};
  DelayLine<Frame> line[2];  // line[d]: frames read on port d, to be written on port 1 - d
  DirectionStats stats[2];
  std::printf(
      "link_emulator ready: %s <-> %s delay %.3f ms jitter %.3f ms (%s) loss %.3f %% reorder %s seed %llu "
      "limit %zu realtime %d\n",
      a.name.c_str(), b.name.c_str(), delay_ms, jitter_ms, distribution.c_str(), loss_pct, cfg.reorder ? "on" : "off",
      static_cast<unsigned long long>(seed), limit, realtime);
  std::fflush(stdout);

  // 64 KiB frames at most (a GSO frame, should one come by) plus the header.
  std::vector<uint8_t> buf(sizeof(VnetHdr) + 65536 + 64);
  std::vector<std::pair<int64_t, Frame>> due;
  bool stop = false;
  while (!stop) {
    int64_t next = INT64_MAX;
    for (const auto& l : line)
      if (!l.empty()) next = std::min(next, l.next_ns());
    timespec timeout{1, 0};  // idle: wake up once a second anyway
    if (next != INT64_MAX) {
      const int64_t wait_ns = std::max<int64_t>(0, next - mono_ns());
      timeout = timespec{static_cast<time_t>(wait_ns / 1'000'000'000), static_cast<long>(wait_ns % 1'000'000'000)};
    }
    pollfd fds[3] = {{a.fd, POLLIN, 0}, {b.fd, POLLIN, 0}, {sig_fd, POLLIN, 0}};
    if (ppoll(fds, 3, &timeout, nullptr) < 0 && errno != EINTR) {
      std::perror("link_emulator: ppoll");
      return 1;
    }
    if (fds[2].revents & POLLIN) stop = true;
    for (int d = 0; d < 2; ++d) {
      if (!(fds[d].revents & POLLIN)) continue;
      // Drain what is there (bounded, so the other direction gets its turn).
      for (int n = 0; n < 256; ++n) {
        sockaddr_ll from{};
        socklen_t from_len = sizeof from;
        const ssize_t len =
            recvfrom(port[d]->fd, buf.data(), buf.size(), MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &from_len);
        if (len < 0) break;
        if (from.sll_pkttype == PACKET_OUTGOING) continue;  // our own write: never forward it back
        const int64_t now = mono_ns();
        ++stats[d].received;
        const auto v = model[d].on_packet(now);
        if (v.drop) {
          ++stats[d].dropped;
          continue;
        }
        if (line[d].size() >= limit) {
          ++stats[d].overflow;
          continue;
        }
        const double sampled_ms = static_cast<double>(v.delay_ns) * 1e-6;
        stats[d].sampled_sum_ms += sampled_ms;
        stats[d].sampled_min_ms = std::min(stats[d].sampled_min_ms, sampled_ms);
        stats[d].sampled_max_ms = std::max(stats[d].sampled_max_ms, sampled_ms);
        line[d].push(v.deliver_at_ns, Frame{std::vector<uint8_t>(buf.begin(), buf.begin() + len), now});
      }
    }
    for (int d = 0; d < 2; ++d) {
      due.clear();
      line[d].pop_due(mono_ns(), due);
      for (auto& [at_ns, frame] : due) {
        const ssize_t sent = send(port[1 - d]->fd, frame.bytes.data(), frame.bytes.size(), 0);
        const int64_t now = mono_ns();
        if (sent != static_cast<ssize_t>(frame.bytes.size())) {
          if (stats[d].send_errors++ == 0)
            std::fprintf(stderr, "link_emulator: send on %s: %s (first of these; counted)\n", port[1 - d]->name.c_str(),
                         sent < 0 ? std::strerror(errno) : "short write");
          continue;
        }
        ++stats[d].forwarded;
        const double actual_ms = static_cast<double>(now - frame.received_ns) * 1e-6;
        const double late_ms = static_cast<double>(now - at_ns) * 1e-6;
        stats[d].actual_sum_ms += actual_ms;
        stats[d].actual_max_ms = std::max(stats[d].actual_max_ms, actual_ms);
        stats[d].late_sum_ms += late_ms;
        stats[d].late_max_ms = std::max(stats[d].late_max_ms, late_ms);
      }
    }
  }
  // Frames still waiting are neither forwarded nor dropped: say how many.
  const std::size_t waiting = line[0].size() + line[1].size();
  DirectionStats total;
  for (int d = 0; d < 2; ++d) {
    print_stats(label[d].c_str(), stats[d], tap_drops(port[d]->fd));
    total.received += stats[d].received;
    total.forwarded += stats[d].forwarded;
    total.dropped += stats[d].dropped;
    total.overflow += stats[d].overflow;
    total.send_errors += stats[d].send_errors;
  }
  std::printf(
      "link_emulator total received %llu forwarded %llu dropped %llu (%.3f %%) overflow %llu send_errors %llu "
      "waiting_at_exit %zu\n",
      static_cast<unsigned long long>(total.received), static_cast<unsigned long long>(total.forwarded),
      static_cast<unsigned long long>(total.dropped),
      100.0 * static_cast<double>(total.dropped) / static_cast<double>(std::max<uint64_t>(1, total.received)),
      static_cast<unsigned long long>(total.overflow), static_cast<unsigned long long>(total.send_errors), waiting);
  return 0;
}
