// echorig bridge: what a node (SimNode, ControllerNode) hands its shell after
// each call: datagrams to publish, in order, and log lines to print.
#pragma once

#include <string>
#include <vector>

#include "echorig/bridge/codec.hpp"

namespace echorig {
namespace bridge {

struct LogLine {
  enum Level { Info, Warn, Error } level = Info;
  std::string text;  // one line, without the program name
};

// printf into a string: a node's log line or CSV row (at most 511 bytes;
// longer text is cut).
std::string textf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

struct Outbox {
  std::vector<Datagram> datagrams;
  std::vector<LogLine> logs;
  bool empty() const { return datagrams.empty() && logs.empty(); }
};

}  // namespace bridge
}  // namespace echorig
