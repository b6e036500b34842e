// quote_untrusted: untrusted text made safe and short for a one-line error message.
#include "core/quote.hpp"

namespace rc::core {

std::string quote_untrusted(std::string_view text, std::size_t max_bytes) {
  static const char hex[] = "0123456789abcdef";
  const bool cut = text.size() > max_bytes;
  const std::string_view shown = cut ? text.substr(0, max_bytes) : text;
  std::string out(1, '\'');
  out.reserve(shown.size() + 8);
  for (const char ch : shown) {
    const auto b = static_cast<unsigned char>(ch);
    if (b == '\'' || b == '\\') {
      out += '\\';
      out += ch;
    } else if (b < 0x20 || b >= 0x7f) {
      out += "\\x";
      out += hex[b >> 4];
      out += hex[b & 0xf];
    } else {
      out += ch;
    }
  }
  out += '\'';
  if (cut) out += "...";
  return out;
}

std::string shown_path(std::string_view path) {
  bool plain = !path.empty() && path.size() <= kShownPathBytes;
  for (const char ch : path) {
    const auto b = static_cast<unsigned char>(ch);
    plain = plain && b > 0x20 && b < 0x7f && b != '\'' && b != '\\';
  }
  return plain ? std::string(path) : quote_untrusted(path, kShownPathBytes);
}

std::string one_line(std::string_view message, std::size_t max_bytes) {
  static const char hex[] = "0123456789abcdef";
  const bool cut = message.size() > max_bytes;
  std::string out;
  out.reserve(cut ? max_bytes + 3 : message.size());
  for (const char ch : cut ? message.substr(0, max_bytes) : message) {
    const auto b = static_cast<unsigned char>(ch);
    if (b < 0x20 || b == 0x7f) {
      out += "\\x";
      out += hex[b >> 4];
      out += hex[b & 0xf];
    } else {
      out += ch;
    }
  }
  if (cut) out += "...";
  return out;
}

}  // namespace rc::core
