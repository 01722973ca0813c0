#include "core/schema.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace quadsim::config {

std::string number_text(double x) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general);  // shortest round-trip, %g style
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

std::string Range::describe() const {
  std::ostringstream s;
  s.precision(10);
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    s << "a number in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  } else if (has_lo) {
    s << "a number " << (lo_open ? "> " : ">= ") << lo;
  } else if (has_hi) {
    s << "a number " << (hi_open ? "< " : "<= ") << hi;
  } else {
    s << "a finite number";
  }
  return s.str();
}

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  if (lo_open ? !(x > lo) : !(x >= lo)) return false;
  if (hi_open ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

}  // namespace quadsim::config
