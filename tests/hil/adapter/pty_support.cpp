// Test support for echorig-hil over pseudo-terminals (see pty_support.hpp).
#include "pty_support.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "../protocol/codec_helpers.hpp"

namespace hiltest {

// ---------------------------------------------------------------- TempDir
TempDir::TempDir() {
  const char* base = std::getenv("TMPDIR");
  std::string tmpl = std::string(base && *base ? base : "/tmp") + "/echorig-hil-test-XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) throw std::runtime_error("mkdtemp failed");
  path_ = buf.data();
}

TempDir::~TempDir() {
  std::string cmd = "rm -rf '" + path_ + "'";
  int rc = std::system(cmd.c_str());
  (void)rc;
}

// ---------------------------------------------------------------- PtyPair
PtyPair::PtyPair() {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
    throw std::runtime_error(std::string("posix_openpt: ") + std::strerror(errno));
  }
  char name[128];
  if (::ptsname_r(master_, name, sizeof name) != 0) throw std::runtime_error("ptsname_r");
  slave_path_ = name;
  slave_ = ::open(name, O_RDWR | O_NOCTTY);
  if (slave_ < 0) throw std::runtime_error(std::string("open slave: ") + std::strerror(errno));
  struct termios t;
  ::tcgetattr(slave_, &t);
  ::cfmakeraw(&t);
  ::tcsetattr(slave_, TCSANOW, &t);
  int fl = ::fcntl(master_, F_GETFL);
  ::fcntl(master_, F_SETFL, fl | O_NONBLOCK);
}

PtyPair::~PtyPair() { close(); }

void PtyPair::close() {
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
  slave_ = master_ = -1;
}

namespace {

int64_t now_ms() {
  using namespace std::chrono;
  return duration_cast<milliseconds>(steady_clock::now().time_since_epoch()).count();
}

// Apply faults to a buffer; returns the number of faults.
uint64_t mangle(std::vector<uint8_t>& b, const FaultSpec& s, Rng& rng) {
  if (s.drop <= 0 && s.corrupt <= 0) return 0;
  uint64_t n = 0;
  std::vector<uint8_t> out;
  out.reserve(b.size());
  for (uint8_t x : b) {
    double u = static_cast<double>(rng.next() >> 11) * (1.0 / 9007199254740992.0);
    if (u < s.drop) {
      ++n;
      continue;
    }
    if (u < s.drop + s.corrupt) {
      uint8_t m = static_cast<uint8_t>(1 + rng.below(255));
      out.push_back(static_cast<uint8_t>(x ^ m));
      ++n;
      continue;
    }
    out.push_back(x);
  }
  b.swap(out);
  return n;
}

// Write all of b to a non-blocking fd (short waits on EAGAIN); false on error.
bool write_all(int fd, const std::vector<uint8_t>& b) {
  size_t off = 0;
  while (off < b.size()) {
    ssize_t w = ::write(fd, b.data() + off, b.size() - off);
    if (w > 0) {
      off += static_cast<size_t>(w);
      continue;
    }
    if (w < 0 && (errno == EAGAIN || errno == EINTR)) {
      struct pollfd p{fd, POLLOUT, 0};
      ::poll(&p, 1, 10);
      continue;
    }
    return false;
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------- FirmwarePeer
FirmwarePeer::FirmwarePeer(int master_fd, FaultSpec faults) : fd_(master_fd), spec_(faults) {
  th_ = std::thread([this] { loop(); });
}

FirmwarePeer::~FirmwarePeer() { stop(); }

void FirmwarePeer::stop() {
  stop_ = true;
  if (th_.joinable()) th_.join();
}

void FirmwarePeer::reset(uint8_t cause) {
  reset_cause_ = cause;
  reset_req_ = true;
}

void FirmwarePeer::with_mcu(const std::function<void(FirmwareMcu&)>& f) {
  std::lock_guard<std::mutex> lk(mu_);
  f(mcu_);
}

void FirmwarePeer::loop() {
  Rng rng_in(spec_.seed), rng_out(spec_.seed ^ 0x5555);
  const int64_t t0 = now_ms();
  // The firmware's clock: microseconds since the peer started.
  const auto clock = [&] {
    using namespace std::chrono;
    const int64_t us =
        duration_cast<microseconds>(steady_clock::now().time_since_epoch()).count();
    return static_cast<uint32_t>(us - t0 * 1000);
  };
  const auto send = [&](std::vector<uint8_t> b) {
    if (b.empty()) return;
    faults_ += mangle(b, spec_, rng_out);
    write_all(fd_, b);
  };
  std::vector<uint8_t> out;
  {
    std::lock_guard<std::mutex> lk(mu_);
    out = mcu_.reset(HIL_RESET_POWER_ON, clock());
  }
  send(out);
  while (!stop_) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      out.clear();
      if (reset_req_.exchange(false)) out = mcu_.reset(reset_cause_, clock());
      const std::vector<uint8_t> more = mcu_.poll(clock());  // timers
      out.insert(out.end(), more.begin(), more.end());
    }
    send(out);
    struct pollfd p{fd_, POLLIN, 0};
    int r = ::poll(&p, 1, 10);
    if (r <= 0) continue;
    if (p.revents & POLLIN) {
      uint8_t buf[512];
      ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n > 0) {
        std::vector<uint8_t> in(buf, buf + n);
        faults_ += mangle(in, spec_, rng_in);
        {
          std::lock_guard<std::mutex> lk(mu_);
          out = mcu_.feed(clock(), in.data(), in.size());
        }
        send(out);
      }
    } else if (p.revents & (POLLHUP | POLLERR)) {
      // No slave open right now (the adapter reconnecting): wait.
      ::usleep(10000);
    }
  }
}

// ---------------------------------------------------------------- FaultRelay
FaultRelay::FaultRelay(int a, int b, FaultSpec faults) : a_(a), b_(b), spec_(faults) {
  th_ = std::thread([this] { loop(); });
}

FaultRelay::~FaultRelay() { stop(); }

void FaultRelay::stop() {
  stop_ = true;
  if (th_.joinable()) th_.join();
}

void FaultRelay::loop() {
  using Clock = std::chrono::steady_clock;
  Rng rng(spec_.seed);
  const auto byte_time = std::chrono::nanoseconds(
      spec_.baud > 0 ? static_cast<int64_t>(10.0e9 / spec_.baud) : 0);
  // Per direction: bytes in flight with the time each leaves the "wire".
  struct Dir {
    std::deque<std::pair<Clock::time_point, uint8_t>> q;
    Clock::time_point line_free{};
  } dir[2];
  while (!stop_) {
    // Deliver what is due.
    auto now = Clock::now();
    for (int i = 0; i < 2; ++i) {
      std::vector<uint8_t> out;
      while (!dir[i].q.empty() && dir[i].q.front().first <= now) {
        out.push_back(dir[i].q.front().second);
        dir[i].q.pop_front();
      }
      if (!out.empty()) write_all(i == 0 ? b_ : a_, out);
    }
    int timeout_ms = 20;
    for (int i = 0; i < 2; ++i) {
      if (!dir[i].q.empty()) timeout_ms = 0;  // busy-wait-free: poll 0, then sleep below
    }
    struct pollfd p[2] = {{a_, POLLIN, 0}, {b_, POLLIN, 0}};
    int r = ::poll(p, 2, timeout_ms);
    if (r <= 0) {
      if (timeout_ms == 0) {
        // Sleep until the next byte is due (at most 1 ms, to read new input).
        auto next = Clock::now() + std::chrono::milliseconds(1);
        for (int i = 0; i < 2; ++i) {
          if (!dir[i].q.empty() && dir[i].q.front().first < next) next = dir[i].q.front().first;
        }
        std::this_thread::sleep_until(next);
      }
      continue;
    }
    bool idle = true;
    for (int i = 0; i < 2; ++i) {
      if (!(p[i].revents & POLLIN)) continue;
      uint8_t buf[512];
      ssize_t n = ::read(p[i].fd, buf, sizeof buf);
      if (n <= 0) continue;
      idle = false;
      bytes_ += static_cast<uint64_t>(n);
      now = Clock::now();
      for (ssize_t k = 0; k < n; ++k) {
        uint8_t x = buf[k];
        double u = static_cast<double>(rng.next() >> 11) * (1.0 / 9007199254740992.0);
        if (u < spec_.drop) {
          ++dropped_;
          continue;
        }
        if (u < spec_.drop + spec_.corrupt) {
          ++corrupted_;
          x = static_cast<uint8_t>(x ^ static_cast<uint8_t>(1 + rng.below(255)));
        }
        Dir& d = dir[i];
        if (d.line_free < now) d.line_free = now;
        d.line_free += byte_time;
        d.q.emplace_back(d.line_free, x);
      }
    }
    if (idle && ((p[0].revents | p[1].revents) & (POLLHUP | POLLERR))) ::usleep(10000);
  }
}

// ---------------------------------------------------------------- Child
Child::Child(const std::vector<std::string>& argv, const std::string& log_path)
    : log_path_(log_path) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive a crashed test
    int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    ::execv(args[0], args.data());
    std::fprintf(stderr, "exec %s: %s\n", args[0], std::strerror(errno));
    ::_exit(127);
  }
}

Child::~Child() {
  if (!reaped_ && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status_, 0);
  }
}

bool Child::running() {
  if (reaped_) return false;
  int st = 0;
  pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    reaped_ = true;
    status_ = st;
    return false;
  }
  return true;
}

int Child::wait(double timeout_s) {
  auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (running()) {
    if (std::chrono::steady_clock::now() >= end) return -1;
    ::usleep(10000);
  }
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return 128 + WTERMSIG(status_);
  return -1;
}

void Child::signal(int sig) {
  if (!reaped_ && pid_ > 0) ::kill(pid_, sig);
}

std::string Child::log() const { return read_file(log_path_); }

namespace {
// True if a datagram arrives for group:port within ms.
bool port_busy(int port, int ms) {
  int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (s < 0) return false;
  int one = 1;
  ::setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
#ifdef SO_REUSEPORT
  ::setsockopt(s, SOL_SOCKET, SO_REUSEPORT, &one, sizeof one);
#endif
  struct sockaddr_in a;
  std::memset(&a, 0, sizeof a);
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = htons(static_cast<uint16_t>(port));
  bool busy = false;
  if (::bind(s, reinterpret_cast<struct sockaddr*>(&a), sizeof a) == 0) {
    struct ip_mreq m;
    m.imr_multiaddr.s_addr = inet_addr("239.255.76.67");
    m.imr_interface.s_addr = htonl(INADDR_ANY);
    ::setsockopt(s, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m);
    struct pollfd p{s, POLLIN, 0};
    busy = ::poll(&p, 1, ms) > 0;
  }
  ::close(s);
  return busy;
}
}  // namespace

std::string pick_lcm_url(int slot) {
  const int base = 17700 + 5 * slot;
  const int start = static_cast<int>(::getpid() % 5);
  int port = base + start;
  for (int k = 0; k < 5; ++k) {
    port = base + (start + k) % 5;
    if (!port_busy(port, 150)) break;
  }
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace hiltest
