// echorig run: a receive-only socket on an LCM udpm:// group (see
// udpm_receiver.hpp).
#include "echorig/run/udpm_receiver.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <memory>

namespace echorig::run {
namespace {

constexpr uint32_t kMagicShort = 0x4c433032;  // "LC02"
constexpr uint32_t kMagicFragment = 0x4c433033;  // "LC03"
constexpr int kBatch = 64;
constexpr size_t kMaxDatagram = 65536;

struct Address {
  std::string group = "239.255.76.67";  // LCM's defaults
  int port = 7667;
  int recv_buf = 2 << 20;
};

// "udpm://[GROUP[:PORT]][?k=v&...]"; false when it is not udpm or is bad.
bool parse(const std::string& url, Address& a) {
  if (url.rfind("udpm://", 0) != 0) return false;
  std::string rest = url.substr(7), query;
  if (const auto q = rest.find('?'); q != std::string::npos) {
    query = rest.substr(q + 1);
    rest = rest.substr(0, q);
  }
  if (const auto c = rest.rfind(':'); c != std::string::npos) {
    char* end = nullptr;
    const long p = std::strtol(rest.c_str() + c + 1, &end, 10);
    if (*end != '\0' || p <= 0 || p > 65535) return false;
    a.port = static_cast<int>(p);
    rest = rest.substr(0, c);
  }
  if (!rest.empty()) a.group = rest;
  const std::string key = "recv_buf_size=";
  size_t at = 0;
  while (at < query.size()) {
    const size_t amp = query.find('&', at);
    const std::string kv = query.substr(at, amp == std::string::npos ? std::string::npos : amp - at);
    if (kv.rfind(key, 0) == 0) {
      const long v = std::strtol(kv.c_str() + key.size(), nullptr, 10);
      if (v > 0 && v <= (1L << 30)) a.recv_buf = static_cast<int>(v);
    }
    if (amp == std::string::npos) break;
    at = amp + 1;
  }
  return true;
}

uint32_t be32(const unsigned char* p) {
  return (static_cast<uint32_t>(p[0]) << 24) | (static_cast<uint32_t>(p[1]) << 16) |
         (static_cast<uint32_t>(p[2]) << 8) | static_cast<uint32_t>(p[3]);
}

int64_t now_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The kernel's receive time of a datagram (SO_TIMESTAMP), else now.
int64_t stamp_of(msghdr& h) {
  for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      return static_cast<int64_t>(tv.tv_sec) * 1000000 + tv.tv_usec;
    }
  }
  return now_utime();
}

}  // namespace

UdpmReceiver::~UdpmReceiver() {
  if (fd_ >= 0) ::close(fd_);
}

std::string UdpmReceiver::open(const std::string& url) {
  Address a;
  if (!parse(url, a)) return "not a udpm:// URL: " + url;
  in_addr group{};
  if (::inet_aton(a.group.c_str(), &group) == 0) return "bad multicast group: " + a.group;
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return std::string("socket: ") + std::strerror(errno);
  const int one = 1;
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<uint16_t>(a.port));
  sa.sin_addr.s_addr = htonl(INADDR_ANY);
  ip_mreq mreq{};
  mreq.imr_multiaddr = group;
  mreq.imr_interface.s_addr = htonl(INADDR_ANY);
  // As LCM does, so every process on the URL shares the port.
  if (::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0 ||
      ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &a.recv_buf, sizeof a.recv_buf) != 0 ||
      ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof one) != 0 ||
      ::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0 ||
      ::setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0) {
    const std::string err = std::strerror(errno);
    ::close(fd);
    return "udpm socket for " + url + ": " + err;
  }
  fd_ = fd;
  // Not zero-filled: only the pages datagrams land in are ever touched.
  buf_.reset(new unsigned char[kBatch * kMaxDatagram]);
  return "";
}

bool UdpmReceiver::wait(int timeout_ms) const {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN) != 0;
}

int UdpmReceiver::drain(const Handler& on, int max) {
  if (fd_ < 0) return 0;
  alignas(cmsghdr) unsigned char ctl[kBatch][CMSG_SPACE(sizeof(timeval))];
  mmsghdr msgs[kBatch];
  iovec iov[kBatch];
  int handled = 0;
  while (handled < max) {
    for (int i = 0; i < kBatch; ++i) {
      iov[i] = {buf_.get() + static_cast<size_t>(i) * kMaxDatagram, kMaxDatagram};
      msgs[i] = {};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
      msgs[i].msg_hdr.msg_control = ctl[i];
      msgs[i].msg_hdr.msg_controllen = sizeof ctl[i];
    }
    const int n = ::recvmmsg(fd_, msgs, kBatch, MSG_DONTWAIT, nullptr);
    if (n <= 0) break;  // EAGAIN (drained), EINTR: the next call goes on
    for (int i = 0; i < n; ++i) {
      handle(static_cast<const unsigned char*>(iov[i].iov_base), msgs[i].msg_len,
             stamp_of(msgs[i].msg_hdr), on);
    }
    handled += n;
    if (n < kBatch) break;
  }
  return handled;
}

void UdpmReceiver::handle(const unsigned char* p, size_t n, int64_t utime, const Handler& on) {
  if (n >= 4 && be32(p) == kMagicFragment) {
    ++fragments_;
    return;
  }
  if (n < 8 || be32(p) != kMagicShort) {
    ++malformed_;
    return;
  }
  const char* channel = reinterpret_cast<const char*>(p + 8);
  const void* nul = std::memchr(channel, '\0', n - 8);
  if (nul == nullptr) {
    ++malformed_;
    return;
  }
  const size_t clen = static_cast<size_t>(static_cast<const char*>(nul) - channel);
  const size_t off = 8 + clen + 1;
  on(channel, p + off, n - off, utime);
}

}  // namespace echorig::run
