#pragma once
// Leading and trailing whitespace off a field of a text file or a command-line list: one
// definition for the readers (waypoint files, experiment reports) and the option parsers.

#include <string_view>

namespace semex {

// True for the ASCII whitespace of the "C" locale (space, \t, \n, \v, \f, \r), independent
// of the process locale, unlike std::isspace.
[[nodiscard]] constexpr bool is_ascii_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

// `s` without its leading and trailing ASCII whitespace (a view into the same characters).
[[nodiscard]] constexpr std::string_view trim_whitespace(std::string_view s) {
  while (!s.empty() && is_ascii_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_ascii_space(s.back())) s.remove_suffix(1);
  return s;
}

}  // namespace semex
