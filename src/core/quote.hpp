// Quoting text that came from outside (file contents, flags) inside an error message.
//
// A message is one line on a terminal: a token copied from a binary file could hold NUL,
// line breaks or terminal escape sequences, and a corrupt "name" could be megabytes long.
// quote_untrusted() puts the text in single quotes, writes every byte outside printable ASCII
// (and the quote and backslash themselves) as an escape, and keeps at most `max_bytes` input
// bytes, marking a cut with "...". It does not validate or reinterpret UTF-8: bytes >= 0x80
// are escaped one by one, so the message stays plain ASCII. shown_path() is the rule for file
// and folder names (left as they are when they are plain, quoted otherwise), one_line() the
// front end's last guard on a whole message.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace rc::core {

// 'text' with control bytes and bytes >= 0x7f as \xNN, ' as \' and \ as \\, cut after
// max_bytes input bytes with ... after the closing quote. Empty text gives ''.
std::string quote_untrusted(std::string_view text, std::size_t max_bytes = 40);

// Longest part of a path a message shows.
inline constexpr std::size_t kShownPathBytes = 200;

// A file or folder name inside a message: as it is when it is at most kShownPathBytes bytes of
// printable ASCII without space, quote or backslash ("run/last.ckpt: ..."), otherwise
// quote_untrusted(path, kShownPathBytes).
std::string shown_path(std::string_view path);

// The whole message as one bounded line: control bytes (and DEL) as \xNN, cut after max_bytes
// bytes with "...". Bytes >= 0x80 are kept (UTF-8 in the project's own messages).
std::string one_line(std::string_view message, std::size_t max_bytes = 1500);

}  // namespace rc::core
