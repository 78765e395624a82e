#include "process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace nr5g::test {

Process::Process(std::vector<std::string> argv, std::map<std::string, std::string> env) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
    std::vector<char*> c;
    for (auto& a : argv) c.push_back(a.data());
    c.push_back(nullptr);
    execvp(c[0], c.data());
    std::fprintf(stderr, "exec %s: %s\n", c[0], std::strerror(errno));
    _exit(127);
  }
  close(fds[1]);
  fd_ = fds[0];
  fcntl(fd_, F_SETFL, O_NONBLOCK);
}

Process::~Process() {
  if (!exited_) {
    kill(-pid_, SIGKILL);
    int st = 0;
    waitpid(pid_, &st, 0);
  }
  if (fd_ >= 0) close(fd_);
}

void Process::drain(int timeout_ms) {
  if (fd_ < 0) return;
  pollfd p{fd_, POLLIN, 0};
  if (poll(&p, 1, timeout_ms) <= 0) return;
  char buf[8192];
  while (true) {
    const ssize_t n = read(fd_, buf, sizeof(buf));
    if (n > 0) {
      out_.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) {
      close(fd_);
      fd_ = -1;
    }
    break;
  }
}

bool Process::running() {
  if (exited_) return false;
  int st = 0;
  if (waitpid(pid_, &st, WNOHANG) == pid_) {
    exited_ = true;
    code_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  }
  return !exited_;
}

int Process::wait(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= until) return -1;
    drain(50);
  }
  while (fd_ >= 0) drain(100);
  return code_;
}

void Process::signal(int sig) { kill(-pid_, sig); }

const std::string& Process::output() {
  drain(0);
  return out_;
}

std::pair<int, std::string> run(std::vector<std::string> argv, std::map<std::string, std::string> env,
                                std::chrono::milliseconds timeout) {
  Process p(std::move(argv), std::move(env));
  const int code = p.wait(timeout);
  return {code, p.output()};
}

namespace {
std::string hex_ipv4(const std::string& h) {
  // /proc/net/udp prints the address as little-endian hex.
  const unsigned long v = std::stoul(h, nullptr, 16);
  std::ostringstream os;
  os << (v & 0xff) << "." << ((v >> 8) & 0xff) << "." << ((v >> 16) & 0xff) << "." << ((v >> 24) & 0xff);
  return os.str();
}
}  // namespace

std::vector<std::string> socket_addresses(pid_t pid) {
  std::set<std::string> inodes;
  const std::string base = "/proc/" + std::to_string(pid);
  const std::string fd_dir = base + "/fd";
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(fd_dir, ec)) {
    const auto target = std::filesystem::read_symlink(e.path(), ec).string();
    if (target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  std::vector<std::string> out;
  for (const char* table : {"udp", "tcp", "udp6", "tcp6"}) {
    std::ifstream in(base + "/net/" + table);  // the pid's own network namespace
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream is(line);
      std::string sl, local, remote, st, queues, tr, retr, uid, timeout, inode;
      is >> sl >> local >> remote >> st >> queues >> tr >> retr >> uid >> timeout >> inode;
      if (!inodes.count(inode)) continue;
      const std::string addr = local.substr(0, local.find(':'));
      out.push_back(addr.size() == 8 ? hex_ipv4(addr) : addr);
    }
  }
  return out;
}

std::string bin(const std::string& name) { return std::string(NR5G_BIN_DIR) + "/" + name; }

}  // namespace nr5g::test
