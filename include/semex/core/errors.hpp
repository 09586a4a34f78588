#pragma once
// Exceptions thrown at the system's boundaries (files, configuration, command line).
// Per-pixel and per-voxel code never throws: bad frames are rejected with a reason instead.

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace semex {

// Base of every semex exception, so the CLI can tell ours from the library's.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A configuration problem: unknown key, wrong type, out-of-range value, missing file.
// The message always names the file and the key path (e.g. "camera.yaml: camera.hfov_deg").
class ConfigError : public Error {
 public:
  using Error::Error;
};

// A problem reading or writing data on disk. The message names the file and, for text
// files, the 1-based line.
class IoError : public Error {
 public:
  IoError(const std::filesystem::path& file, const std::string& message);
  IoError(const std::filesystem::path& file, std::size_t line, const std::string& message);
};

// Thrown by Config::validate() for one field; the config loader adds file and key path.
class InvalidField : public Error {
 public:
  InvalidField(std::string field, const std::string& message)
      : Error(message), field_(std::move(field)) {}
  [[nodiscard]] const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// Throws InvalidField(field, message) unless `ok`. Used inside validate().
inline void check_field(bool ok, const char* field, const std::string& message) {
  if (!ok) throw InvalidField(field, message);
}

// The commonest check_field condition: a finite value above zero (NaN and +inf fail).
[[nodiscard]] inline bool is_positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace semex
