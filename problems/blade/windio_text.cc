#include "problems/blade/windio_text.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace bladepath {

std::string Printable(const std::string& text) {
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out += c;
    } else {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  return out;
}

bool DecodeNumber(std::string_view text, double& v) {
  std::string_view t = text;
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) {
    t.remove_suffix(1);
  }
  const bool decimal = !t.empty() &&
                       t.find_first_not_of("0123456789.eE+-") == t.npos &&
                       t.find_first_of("0123456789") != t.npos &&
                       t.front() != 'e' && t.front() != 'E';
  if (decimal) {
    const char* first = t.data();
    if (*first == '+' && t.size() > 1 && first[1] != '+' && first[1] != '-') {
      ++first;  // from_chars takes no '+'
    }
    const char* last = t.data() + t.size();
    const std::from_chars_result r = std::from_chars(first, last, v);
    if (r.ec == std::errc() && r.ptr == last) return true;
    if (r.ec == std::errc::result_out_of_range && r.ptr == last) {
      // Underflow reads as strtod's denormal or zero; overflow is refused.
      v = std::strtod(std::string(t).c_str(), nullptr);
      return std::isfinite(v);
    }
    return false;
  }
  for (const char* s : {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"}) {
    if (text == s) return (v = HUGE_VAL), true;
  }
  for (const char* s : {"-.inf", "-.Inf", "-.INF"}) {
    if (text == s) return (v = -HUGE_VAL), true;
  }
  for (const char* s : {".nan", ".NaN", ".NAN"}) {
    if (text == s) return (v = std::nan("")), true;
  }
  return false;
}

}  // namespace bladepath
