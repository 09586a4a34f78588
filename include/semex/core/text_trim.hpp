#pragma once
// Fields of a line of a text file or a command-line list, and their leading and trailing
// whitespace: one definition for the readers (waypoint files, TUM index files, experiment
// reports) and the option parsers.

#include <string_view>
#include <vector>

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

// The fields between commas, each trimmed; an empty field is kept (",a,,b" gives four), so a
// reader can report a missing value.
[[nodiscard]] inline std::vector<std::string_view> split_at_commas(std::string_view text) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    fields.push_back(trim_whitespace(text.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

// The fields between runs of separators (is_separator(char) true), none empty: " a  b " gives
// two.
template <class IsSeparator>
[[nodiscard]] std::vector<std::string_view> split_at_runs(std::string_view text,
                                                          IsSeparator is_separator) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && is_separator(text[i])) ++i;
    const std::size_t start = i;
    while (i < text.size() && !is_separator(text[i])) ++i;
    if (i > start) fields.push_back(text.substr(start, i - start));
  }
  return fields;
}

}  // namespace semex
