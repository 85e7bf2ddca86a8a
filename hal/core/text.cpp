#include "hal/text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace usv::hal {

namespace {

// std::from_chars takes no leading '+'; one is allowed before a digit or a point.
std::string_view without_plus(std::string_view text) {
  if (text.size() >= 2 && text[0] == '+' && text[1] != '+' && text[1] != '-') text.remove_prefix(1);
  return text;
}

}  // namespace

bool parse_number(std::string_view text, double& out) {
  text = without_plus(text);
  double x = 0.0;
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, x, std::chars_format::general);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(x)) return false;
  out = x;
  return true;
}

bool parse_integer(std::string_view text, long& out) {
  text = without_plus(text);
  long x = 0;
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, x, 10);
  if (text.empty() || ec != std::errc() || ptr != end) return false;
  out = x;
  return true;
}

std::string printable(std::string_view text, std::size_t max_bytes) {
  const bool cut = max_bytes != 0 && text.size() > max_bytes;
  if (cut) text = text.substr(0, max_bytes);
  std::string out;
  out.reserve(text.size() + 3);
  for (const char ch : text) {
    const auto byte = static_cast<unsigned char>(ch);
    if (byte >= 0x20 && byte < 0x7F) {
      out += ch;
    } else {
      char buf[5];
      (void)std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned>(byte));
      out += buf;
    }
  }
  if (cut) out += "...";
  return out;
}

}  // namespace usv::hal
