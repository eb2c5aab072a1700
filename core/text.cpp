#include "core/text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace rlnav {

std::string shortest_text(double v) {
  char b[40];
  for (int prec : {6, 10, 15, 16, 17}) {
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}

static std::string printed(double v, const char* format) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

std::string csv_number(double v, const char* format) { return std::isfinite(v) ? printed(v, format) : ""; }
std::string md_number(double v, const char* format) { return std::isfinite(v) ? printed(v, format) : "-"; }

bool parse_double(const std::string& text, double& out, std::string& why) {
  why = "not a number";
  // strtod also reads hex, inf, nan and leading spaces: refuse them before it sees the text.
  bool digit = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c >= '0' && c <= '9') {
      digit = true;
    } else if (!(c == '.' || c == '+' || c == '-' || c == 'e' || c == 'E')) {
      return false;
    }
  }
  if (!digit) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return false;
  if (errno == ERANGE && std::isinf(v)) {
    why = "out of range (beyond +-1.8e308)";
    return false;
  }
  out = v;  // an underflow (ERANGE with a tiny or zero value) is still the number written
  return true;
}

}  // namespace rlnav
