#pragma once
// Numbers in text files (mesh files, sequence index files, calibration and waypoint files,
// report tables), locale-independent (std::from_chars / std::to_chars), unlike printf and
// iostreams. Parsing: the whole token must be the number; a leading '+' (which some exporters
// write, and from_chars refuses) is accepted.

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

namespace semex {

// The whole token as a number, or nullopt when it is not one. Values beyond double's range
// come back as +-inf (so callers report them as non-finite), underflow as 0 or a denormal.
[[nodiscard]] inline std::optional<double> parse_double(std::string_view token) {
  // from_chars rejects a leading '+', which some exporters write.
  if (token.size() > 1 && token.front() == '+' && token[1] != '-') token.remove_prefix(1);
  double value = 0.0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ptr != end || token.empty()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    // Rare: let strtod decide between overflow (HUGE_VAL) and underflow (0 or denormal).
    const std::string copy(token);
    return std::strtod(copy.c_str(), nullptr);
  }
  if (ec != std::errc()) return std::nullopt;
  return value;
}

// The whole token as a base-10 integer, or nullopt when it is not one or overflows.
[[nodiscard]] inline std::optional<long long> parse_integer(std::string_view token) {
  if (token.size() > 1 && token.front() == '+' && token[1] != '-') token.remove_prefix(1);
  long long value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end || token.empty()) return std::nullopt;
  return value;
}

// The shortest text that reads back as exactly the same double ("nan", "inf" for those).
[[nodiscard]] inline std::string format_double(double value) {
  std::array<char, 64> buf{};  // any double's shortest form fits in 24 characters
  const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return ec == std::errc() ? std::string(buf.data(), ptr) : std::string("nan");
}

// `value` with `decimals` decimals ("12.34" for 2; decimals is clamped to [0, 9]), the same
// in every locale; `undefined` (a table's "n/a" or "-") when value is NaN or infinite.
[[nodiscard]] inline std::string format_fixed(double value, int decimals,
                                              std::string_view undefined) {
  if (!std::isfinite(value)) return std::string(undefined);
  std::array<char, 64> buf{};
  const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value,
                                       std::chars_format::fixed, std::clamp(decimals, 0, 9));
  return ec == std::errc() ? std::string(buf.data(), ptr) : std::string(undefined);
}

}  // namespace semex
