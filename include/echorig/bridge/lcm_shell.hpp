// echorig bridge: the shell loop that puts a node (SimNode, ControllerNode)
// on a real lcm::LCM. The only part of the bridge with I/O; header-only.
//
// A node has: on_message(channel, data, size, now_us), on_timer(now_us),
// next_deadline_us(), finished(). run_node() subscribes it to `channels`
// (deep queues, see kSubscriptionQueue), then until node.finished() or
// `stop` is set: waits for a message or the node's next deadline (at most
// 50 ms, so a signal is noticed promptly), delivers it, calls on_timer and
// then `flush()` (the caller publishes the outbox). On `stop` it calls
// `on_stop(now_us)` and `flush()` once more. Returns 0, or 1 when LCM's
// receive fails.
#pragma once

#include <lcm/lcm-cpp.hpp>
#include <lcm/lcm.h>

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "echorig/bridge/channels.hpp"
#include "echorig/bridge/outbox.hpp"

namespace echorig {
namespace bridge {

// Monotonic wall clock, microseconds: the clock every shell injects.
inline int64_t steady_now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Why `url` cannot be opened, known before lcm::LCM tries, or "". LCM
// 1.3.1's tcpq provider without its server does not fail: it retries,
// then aborts the process on its first handle() or publish() (FD_SET of
// the socket -1). So a tcpq:// URL is tried first: a TCP connection to its
// HOST:PORT (default 7700) within 2 s of wall time.
inline std::string lcm_open_problem(const std::string& url) {
  if (url.rfind("tcpq://", 0) != 0) return {};
  std::string hostport = url.substr(7);
  hostport = hostport.substr(0, hostport.find_first_of("?/"));
  std::string host = hostport, port = "7700";
  if (const size_t c = hostport.rfind(':'); c != std::string::npos) {
    host = hostport.substr(0, c);
    port = hostport.substr(c + 1);
  }
  if (host.empty()) host = "127.0.0.1";
  const std::string why = "no LCM TCP server answers at " + host + ":" + port +
                          " (tcpq:// needs one running, e.g. java -cp lcm.jar lcm.lcm.TCPService)";
  addrinfo hints{}, *res = nullptr;
  hints.ai_socktype = SOCK_STREAM;
  if (::getaddrinfo(host.c_str(), port.c_str(), &hints, &res) != 0 || !res) return why;
  bool ok = false;
  for (addrinfo* a = res; a && !ok; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) continue;
    if (::connect(fd, a->ai_addr, a->ai_addrlen) == 0) {
      ok = true;
    } else if (errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      int err = 0;
      socklen_t len = sizeof err;
      ok = ::poll(&p, 1, 2000) == 1 && ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) == 0 &&
           err == 0;
    }
    ::close(fd);
  }
  ::freeaddrinfo(res);
  return ok ? std::string() : why;
}

// Publishes an outbox's datagrams (false if any publish failed).
inline bool publish_all(lcm::LCM& lcm, const std::vector<Datagram>& gs) {
  bool ok = true;
  for (const Datagram& g : gs)
    ok = lcm.publish(g.channel, g.data.data(), static_cast<unsigned>(g.data.size())) == 0 && ok;
  return ok;
}

template <class Node, class Flush, class OnStop>
int run_node(lcm::LCM& lcm, Node& node, const std::vector<const char*>& channels,
             const volatile sig_atomic_t& stop, Flush flush, OnStop on_stop) {
  // The C API with a plain trampoline: Debian's LCM 1.3.1 C++ subscribe()
  // templates misdeliver user data under UBSan (debug-asan preset).
  struct Tramp {
    static void on(const lcm_recv_buf_t* rb, const char* channel, void* self) {
      static_cast<Node*>(self)->on_message(channel, rb->data,
                                           static_cast<size_t>(rb->data_size), steady_now_us());
    }
  };
  std::vector<lcm_subscription_t*> subs;
  for (const char* ch : channels) {
    lcm_subscription_t* s = lcm_subscribe(lcm.getUnderlyingLCM(), ch, &Tramp::on, &node);
    if (s) lcm_subscription_set_queue_capacity(s, kSubscriptionQueue);
    subs.push_back(s);
  }
  int status = 0;
  flush();
  while (!node.finished()) {
    if (stop) {
      on_stop(steady_now_us());
      flush();
      break;
    }
    const int64_t wait = node.next_deadline_us() - steady_now_us();
    const int ms = static_cast<int>(std::clamp<int64_t>((wait + 999) / 1000, 0, 50));
    if (lcm.handleTimeout(ms) < 0 && errno != EINTR) {
      status = 1;
      break;
    }
    node.on_timer(steady_now_us());
    flush();
  }
  for (lcm_subscription_t* s : subs)
    if (s) lcm_unsubscribe(lcm.getUnderlyingLCM(), s);
  return status;
}

}  // namespace bridge
}  // namespace echorig
