#include "ptv/core/format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ptv {
namespace {

// NaN and infinities spelled the same by every function.
bool special(double v, std::string& out) {
  if (std::isnan(v)) out = "NaN";
  else if (std::isinf(v)) out = v > 0 ? "inf" : "-inf";
  else return false;
  return true;
}

}  // namespace

std::string format_exact(double v) {
  std::string s;
  if (special(v, s)) return s;
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  return std::string(buf, r.ptr);
}

std::string format_sig(double v, int significant) {
  std::string s;
  if (special(v, s)) return s;
  // Round in decimal (printf), then the shortest text of the rounded value:
  // 24803 -> "24800", not "2.48e+04"; 19.049999999999997 -> "19.05".
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*e", (significant < 1 ? 1 : significant) - 1, v);
  return format_exact(std::strtod(buf, nullptr));
}

std::string format_fixed(double v, int decimals) {
  std::string s;
  if (special(v, s)) return s;
  char buf[352];  // %.f of 1e308 has 309 digits before the point
  std::snprintf(buf, sizeof buf, "%.*f", decimals < 0 ? 0 : decimals, v);
  return buf;
}

std::string shortened(std::string_view text, std::size_t max) {
  if (text.size() <= max) return std::string(text);
  std::size_t cut = max;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // a UTF-8 continuation byte
  return std::string(text.substr(0, cut)) + "... (" + std::to_string(text.size() - cut) + " more bytes)";
}

std::string quoted_text(std::string_view text, std::size_t max) {
  // Appended piece by piece: gcc 12 warns falsely (-Wrestrict) on "'" + s.
  std::string out(1, '\'');
  if (text.size() <= max) {
    out += text;
    out += '\'';
    return out;
  }
  const std::string s = shortened(text, max);
  const auto dots = s.rfind("... (");
  out.append(s, 0, dots);
  out += '\'';
  out.append(s, dots, std::string::npos);
  return out;
}

}  // namespace ptv
