// Quoting text that came from outside (file contents, flags) inside an error message.
//
// A message is one line on a terminal: a token copied from a binary file could hold NUL,
// line breaks or terminal escape sequences, and a corrupt "name" could be megabytes long.
// quote_untrusted() puts the text in single quotes, writes every byte outside printable ASCII
// (and the quote and backslash themselves) as an escape, and keeps at most `max_bytes` input
// bytes, marking a cut with "...". It does not validate or reinterpret UTF-8: bytes >= 0x80
// are escaped one by one, so the message stays plain ASCII.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace rc::core {

// 'text' with control bytes and bytes >= 0x7f as \xNN, ' as \' and \ as \\, cut after
// max_bytes input bytes with ... after the closing quote. Empty text gives ''.
std::string quote_untrusted(std::string_view text, std::size_t max_bytes = 40);

}  // namespace rc::core
