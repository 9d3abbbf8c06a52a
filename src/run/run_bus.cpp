// echorig run: the run's subscriber and recorder (see run_bus.hpp).
#include "echorig/run/run_bus.hpp"

#include <lcm/lcm-cpp.hpp>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <thread>

namespace echorig::run {

using report::wire::Channel;

namespace {
constexpr const char* kSelfTestChannel = "LCM_SELF_TEST";  // LCM's own start-up probe
constexpr size_t kMaxOtherIds = 8;
}  // namespace

RunBus::RunBus(lcm::LCM& lcm, report::RunRecorder& rec, BusLimits limits)
    : lcm_(lcm), rec_(rec), lim_(limits),
      barrier_channel_("ECHORIG_RUN_BARRIER_" + std::to_string(static_cast<long>(::getpid()))) {}

RunBus::~RunBus() { close_log(); }

bool RunBus::open_log(const std::string& path) {
  log_ = std::make_unique<lcm::LogFile>(path, "w");
  if (!log_->good()) {
    log_.reset();
    return false;
  }
  return true;
}

void RunBus::close_log() { log_.reset(); }

std::string RunBus::receive_directly(const std::string& url) { return raw_.open(url); }

void RunBus::subscribe() {
  if (raw_.is_open()) return;  // everything comes through raw_
  for (int i = 0; i < report::wire::kChannelCount; ++i) {
    const char* name = report::wire::channel_name(static_cast<Channel>(i));
    lcm::Subscription* s = lcm_.subscribe(name, &RunBus::on_message, this);
    if (s != nullptr) s->setQueueCapacity(lim_.queue_per_channel);
  }
  for (const std::string& name : {std::string(kSelfTestChannel), barrier_channel_}) {
    lcm::Subscription* s = lcm_.subscribe(name, &RunBus::on_handshake, this);
    if (s != nullptr) s->setQueueCapacity(100);
  }
}

int RunBus::pump(int nap_ms) {
  if (nap_ms > 0) {
    // One nanosleep, not sleep_for: that one resumes after a signal.
    const timespec ts{nap_ms / 1000, static_cast<long>(nap_ms % 1000) * 1000000L};
    ::nanosleep(&ts, nullptr);
  }
  return drain();
}

int RunBus::drain() {
  // Bounded: the queues are, so this ends; the cap only guards a flood
  // arriving as fast as it is handled.
  constexpr int kCap = 200000;
  if (raw_.is_open()) {
    return raw_.drain(
        [this](const char* ch, const void* d, size_t n, int64_t t) { on_datagram(ch, d, n, t); },
        kCap);
  }
  int n = 0;
  while (n < kCap && lcm_.handleTimeout(0) > 0) ++n;
  return n;
}

int RunBus::await(int timeout_ms) {
  if (raw_.is_open()) {
    raw_.wait(timeout_ms);
    return drain();
  }
  const int first = lcm_.handleTimeout(timeout_ms) > 0 ? 1 : 0;
  return first + drain();
}

bool RunBus::barrier(double timeout_s) {
  const int64_t want = ++barrier_sent_;
  const std::string payload = std::to_string(want);
  lcm_.publish(barrier_channel_, payload.data(), static_cast<unsigned>(payload.size()));
  const auto t0 = std::chrono::steady_clock::now();
  while (barrier_seen_ < want) {
    await(10);
    if (std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(timeout_s)) {
      return false;
    }
  }
  return true;
}

void RunBus::on_handshake(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  handshake(channel, rbuf->data, rbuf->data_size);
}

void RunBus::handshake(const std::string& channel, const void* data, size_t size) {
  if (channel == kSelfTestChannel) {
    ++self_tests_;
    return;
  }
  const std::string payload(static_cast<const char*>(data), size);
  if (payload == std::to_string(barrier_sent_)) barrier_seen_ = barrier_sent_;
}

void RunBus::on_datagram(const char* channel, const void* data, size_t size, int64_t recv_utime) {
  const std::string ch(channel);
  if (ch == kSelfTestChannel || ch == barrier_channel_) return handshake(ch, data, size);
  message(ch, data, size, recv_utime);
}

bool RunBus::is_own(Channel c, int64_t id) {
  const bool adapter = c == Channel::HilBoot || c == Channel::HilStatus ||
                       c == Channel::HilError || c == Channel::HilStats ||
                       c == Channel::AvrPins;
  if (adapter && id == 0) return true;  // the board side before its first tick
  if (run_id_) return id == *run_id_;
  // The first message of our sim, unless its id was seen before our sim
  // started (that is another run's).
  const bool seen_before =
      std::find(other_ids_.begin(), other_ids_.end(), id) != other_ids_.end();
  if (report::wire::from_sim(c) && sim_started_ && !seen_before) {
    run_id_ = id;
    return true;
  }
  return false;
}

void RunBus::on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  message(channel, rbuf->data, rbuf->data_size, rbuf->recv_utime);
}

void RunBus::message(const std::string& channel, const void* data, size_t size,
                     int64_t recv_utime) {
  const Channel c = report::wire::channel_of(channel);
  if (c == Channel::Unknown) return;
  if (size > lim_.max_message_bytes) {
    rec_.note_malformed();
    return;
  }
  const auto id = report::wire::run_id_of(c, data, size);
  if (!id) {
    rec_.note_malformed();
    return;
  }
  if (!is_own(c, *id)) {
    ++foreign_;
    if (other_ids_.size() < kMaxOtherIds &&
        std::find(other_ids_.begin(), other_ids_.end(), *id) == other_ids_.end()) {
      other_ids_.push_back(*id);
    }
    return;
  }
  if (per_channel_[idx(c)] >= lim_.max_per_channel) return;
  ++per_channel_[idx(c)];
  ++own_;
  record(channel, data, size, recv_utime);
  if (c == Channel::HilStats) {
    const auto link = report::wire::decode_hil_stats_link(data, size);
    if (link && link->state == "running" && link->port == hil_port_) hil_running_ = true;
  }
  rec_.feed_raw(channel, data, static_cast<int>(size));
}

void RunBus::record(const std::string& channel, const void* data, size_t size,
                    int64_t recv_utime) {
  if (!log_) return;
  const int64_t bytes = static_cast<int64_t>(size + channel.size()) + 32;
  if (log_bytes_ + bytes > lim_.max_log_bytes) {
    log_truncated_ = true;
    return;
  }
  lcm::LogEvent ev{};
  ev.eventnum = logged_;
  ev.timestamp = recv_utime;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(size);
  ev.data = const_cast<void*>(data);
  if (log_->writeEvent(&ev) == 0) {
    ++logged_;
    log_bytes_ += bytes;
  }
}

}  // namespace echorig::run
