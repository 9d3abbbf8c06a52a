// textf (outbox.hpp): printf into a std::string.
#include "echorig/bridge/outbox.hpp"

#include <cstdarg>
#include <cstdio>

namespace echorig {
namespace bridge {

std::string textf(const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return buf;
}

}  // namespace bridge
}  // namespace echorig
