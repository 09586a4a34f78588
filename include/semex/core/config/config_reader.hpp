#pragma once
// Typed, strict access to one map of the configuration. Components fill their Config
// structs through it (their from_config functions) and never touch yaml-cpp themselves.
//
//   CameraConfig c;                       // defaults
//   r.get("width", c.width).get("hfov_deg", c.hfov_deg);
//   r.finish();                           // unknown keys -> ConfigError
//   r.validate(c);                        // c.validate() errors get file + key path

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <array>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "semex/core/errors.hpp"

namespace semex {

class ConfigReader {
 public:
  ConfigReader(YAML::Node node, std::string path,
               std::shared_ptr<const std::map<std::string, std::string>> origins,
               std::string base_directory);

  // Reads `key` into `out` if present (absent keeps the default). A value of the wrong
  // type, or an empty value (`key:` alone), is a ConfigError. Supported: bool, int, double, float,
  // std::string, std::vector<double|int|std::string>, Eigen::Vector3d, std::array<double, 3>.
  template <class T>
  ConfigReader& get(std::string_view key, T& out);
  // As get(), but a missing key is a ConfigError.
  template <class T>
  ConfigReader& require(std::string_view key, T& out);

  // True if the key is written, even with an empty value.
  [[nodiscard]] bool has(std::string_view key) const;
  // A nested map (a missing key gives an empty map, so defaults apply).
  [[nodiscard]] ConfigReader child(std::string_view key) const;
  // The items of a sequence of maps.
  [[nodiscard]] std::vector<ConfigReader> items(std::string_view key) const;
  // The keys of this map in document order (for maps keyed by name, such as materials).
  [[nodiscard]] std::vector<std::string> keys() const;
  // Marks a key as consumed without reading it (it is handled elsewhere).
  void skip(std::string_view key) const;

  // Throws a ConfigError naming every key of this map that nothing read.
  void finish() const;

  // Runs config.validate(); an InvalidField becomes a ConfigError with file and key path.
  template <class C>
  void validate(const C& config) const {
    try {
      config.validate();
    } catch (const InvalidField& e) {
      fail(e.field(), e.what());
    }
  }

  // Throws ConfigError("<file>: <path>.<key>: <message>").
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;

  [[nodiscard]] std::string key_path(std::string_view key) const;
  [[nodiscard]] std::string origin_of(std::string_view key) const;
  [[nodiscard]] const std::string& path() const { return path_; }
  // Resolves path `p`, the value of `key`, against the directory of the file that wrote the
  // key (the working directory when it came from --set); absolute paths stay as they are.
  [[nodiscard]] std::string resolve_path(std::string_view key, const std::string& p) const;

 private:
  [[nodiscard]] YAML::Node lookup(std::string_view key) const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<const std::map<std::string, std::string>> origins_;
  std::string base_directory_;
  std::shared_ptr<std::set<std::string>> consumed_ = std::make_shared<std::set<std::string>>();
};

}  // namespace semex
