#pragma once
// Line-by-line scanning of whitespace-separated tokens, shared by the OBJ reader and the PLY
// reader (its header and ascii body). std::from_chars keeps it fast (a 1M-triangle OBJ is
// tens of MB) and independent of the C locale, so "1.5" never parses as 1 under de_DE.

#include <charconv>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include "semex/core/number_text.hpp"

namespace semex {

// Walks `text` one line at a time, knowing the 1-based number of each line for messages.
class TextLines {
 public:
  explicit TextLines(std::string_view text, std::size_t lines_before = 0)
      : text_(text), line_number_(lines_before) {}

  // The next line without its "\n" or "\r\n"; false once the text is used up.
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const char* begin = text_.data() + pos_;
    const void* newline = std::memchr(begin, '\n', text_.size() - pos_);
    const std::size_t length =
        newline != nullptr ? static_cast<std::size_t>(static_cast<const char*>(newline) - begin)
                           : text_.size() - pos_;
    pos_ += length + (newline != nullptr ? 1 : 0);
    line = std::string_view(begin, length);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_number_;
    return true;
  }

  // 1-based number of the line last returned by next().
  [[nodiscard]] std::size_t line_number() const { return line_number_; }
  // Bytes consumed so far, i.e. where the line after the last returned one starts.
  [[nodiscard]] std::size_t offset() const { return pos_; }
  [[nodiscard]] std::size_t remaining() const { return text_.size() - pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_number_ = 0;
};

[[nodiscard]] inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// Splits the next blank-delimited token off the front of `rest`; empty when none is left.
[[nodiscard]] inline std::string_view next_token(std::string_view& rest) {
  std::size_t begin = 0;
  while (begin < rest.size() && is_blank(rest[begin])) ++begin;
  std::size_t end = begin;
  while (end < rest.size() && !is_blank(rest[end])) ++end;
  const std::string_view token = rest.substr(begin, end - begin);
  rest.remove_prefix(end);
  return token;
}

}  // namespace semex
