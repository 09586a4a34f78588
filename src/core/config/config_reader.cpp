#include "semex/core/config/config_reader.hpp"

#include <filesystem>

namespace semex {
namespace {

template <class T>
const char* type_name();
template <>
const char* type_name<bool>() {
  return "a boolean (true/false)";
}
template <>
const char* type_name<int>() {
  return "an integer";
}
template <>
const char* type_name<double>() {
  return "a number";
}
template <>
const char* type_name<float>() {
  return "a number";
}
template <>
const char* type_name<std::string>() {
  return "a string";
}

// "a list of numbers": the plural without the article.
template <class T>
const char* plural_name();
template <>
const char* plural_name<int>() {
  return "integers";
}
template <>
const char* plural_name<double>() {
  return "numbers";
}
template <>
const char* plural_name<std::string>() {
  return "strings";
}

template <class T>
std::string value_description() {
  if constexpr (std::is_same_v<T, Eigen::Vector3d> || std::is_same_v<T, std::array<double, 3>>) {
    return "a list of 3 numbers";
  } else if constexpr (std::is_same_v<T, std::vector<double>> ||
                       std::is_same_v<T, std::vector<int>> ||
                       std::is_same_v<T, std::vector<std::string>>) {
    return std::string("a list of ") + plural_name<typename T::value_type>();
  } else {
    return type_name<T>();
  }
}

template <class T>
bool scalar_as(const YAML::Node& node, T& out) {
  if (!node.IsScalar()) return false;
  try {
    out = node.as<T>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

}  // namespace

ConfigReader::ConfigReader(YAML::Node node, std::string path,
                           std::shared_ptr<const std::map<std::string, std::string>> origins,
                           std::string base_directory)
    : node_(std::move(node)),
      path_(std::move(path)),
      origins_(std::move(origins)),
      base_directory_(std::move(base_directory)) {}

std::string ConfigReader::key_path(std::string_view key) const {
  if (key.empty()) return path_;
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string ConfigReader::origin_of(std::string_view key) const {
  // The longest key-path prefix with a recorded origin names the file.
  std::string p = key_path(key);
  while (!p.empty()) {
    if (auto it = origins_->find(p); it != origins_->end()) return it->second;
    const auto dot = p.rfind('.');
    if (dot == std::string::npos) break;
    p.resize(dot);
  }
  // Set by no file: the root file, which is where it would go.
  if (auto it = origins_->find(""); it != origins_->end()) return it->second;
  return "config";
}

void ConfigReader::fail(std::string_view key, std::string_view message) const {
  throw ConfigError(origin_of(key) + ": " + key_path(key) + ": " + std::string(message));
}

YAML::Node ConfigReader::lookup(std::string_view key) const {
  const YAML::Node& view = node_;
  if (!view.IsMap()) return YAML::Node();
  consumed_->insert(std::string(key));
  return view[std::string(key)];
}

bool ConfigReader::has(std::string_view key) const {
  const YAML::Node& view = node_;
  return view.IsMap() && view[std::string(key)].IsDefined();
}

template <class T>
ConfigReader& ConfigReader::get(std::string_view key, T& out) {
  const YAML::Node node = lookup(key);
  if (!node.IsDefined()) return *this;
  // `key:` with nothing after it is YAML null: an error, not the default, since the writer
  // clearly meant to set something.
  if (node.IsNull()) fail(key, std::string("empty value, expected ") + value_description<T>());
  if constexpr (std::is_same_v<T, Eigen::Vector3d> || std::is_same_v<T, std::array<double, 3>>) {
    if (!node.IsSequence() || node.size() != 3) fail(key, "expected a list of 3 numbers");
    for (std::size_t i = 0; i < 3; ++i) {
      double v = 0;
      if (!scalar_as(node[i], v)) fail(key, "expected a list of 3 numbers");
      out[static_cast<int>(i)] = v;
    }
  } else if constexpr (std::is_same_v<T, std::vector<double>> ||
                       std::is_same_v<T, std::vector<int>> ||
                       std::is_same_v<T, std::vector<std::string>>) {
    using V = typename T::value_type;
    if (!node.IsSequence()) fail(key, std::string("expected a list of ") + plural_name<V>());
    T values;
    for (std::size_t i = 0; i < node.size(); ++i) {
      V v{};
      if (!scalar_as(node[i], v)) {
        fail(std::string(key) + "." + std::to_string(i), std::string("expected ") + type_name<V>());
      }
      values.push_back(v);
    }
    out = std::move(values);
  } else {
    T v{};
    if (!scalar_as(node, v)) fail(key, std::string("expected ") + type_name<T>());
    out = v;
  }
  return *this;
}

template <class T>
ConfigReader& ConfigReader::require(std::string_view key, T& out) {
  if (!has(key)) {
    consumed_->insert(std::string(key));
    fail(key, "required key is missing");
  }
  return get(key, out);
}

#define SEMEX_INSTANTIATE(T)                                         \
  template ConfigReader& ConfigReader::get<T>(std::string_view, T&); \
  template ConfigReader& ConfigReader::require<T>(std::string_view, T&);
SEMEX_INSTANTIATE(bool)
SEMEX_INSTANTIATE(int)
SEMEX_INSTANTIATE(double)
SEMEX_INSTANTIATE(float)
SEMEX_INSTANTIATE(std::string)
SEMEX_INSTANTIATE(std::vector<double>)
SEMEX_INSTANTIATE(std::vector<int>)
SEMEX_INSTANTIATE(std::vector<std::string>)
SEMEX_INSTANTIATE(Eigen::Vector3d)
using Array3d = std::array<double, 3>;
SEMEX_INSTANTIATE(Array3d)
#undef SEMEX_INSTANTIATE

ConfigReader ConfigReader::child(std::string_view key) const {
  const YAML::Node node = lookup(key);
  const bool present = node.IsDefined() && !node.IsNull();
  if (present && !node.IsMap()) fail(key, "expected a map of keys");
  // A missing key reads as an empty map, so the defaults apply. (Never assign to `node`
  // here: yaml-cpp throws when assigning through the handle of a missing key.)
  return ConfigReader(present ? node : YAML::Node(YAML::NodeType::Map), key_path(key), origins_,
                      base_directory_);
}

std::vector<ConfigReader> ConfigReader::items(std::string_view key) const {
  const YAML::Node node = lookup(key);
  std::vector<ConfigReader> result;
  if (!node || node.IsNull()) return result;
  if (!node.IsSequence()) fail(key, "expected a list");
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item_key = std::string(key) + "." + std::to_string(i);
    if (!node[i].IsMap()) fail(item_key, "expected a map of keys");
    result.emplace_back(node[i], key_path(item_key), origins_, base_directory_);
  }
  return result;
}

std::vector<std::string> ConfigReader::keys() const {
  std::vector<std::string> result;
  const YAML::Node& view = node_;
  if (!view.IsMap()) return result;
  for (const auto& kv : view) result.push_back(kv.first.as<std::string>());
  return result;
}

void ConfigReader::skip(std::string_view key) const { consumed_->insert(std::string(key)); }

void ConfigReader::finish() const {
  const YAML::Node& view = node_;
  if (!view.IsMap()) return;
  for (const auto& kv : view) {
    const auto key = kv.first.as<std::string>();
    if (!consumed_->count(key)) fail(key, "unknown key");
  }
}

std::string ConfigReader::resolve_path(std::string_view key, const std::string& p) const {
  const std::filesystem::path path(p);
  if (path.is_absolute()) return p;
  // Relative to the file that wrote the key (as includes are), or to the working directory
  // for a --set on the command line.
  const std::string origin = origin_of(key);
  std::filesystem::path dir;
  if (origin.rfind("--set ", 0) == 0) {
    dir = std::filesystem::current_path();
  } else {
    dir = std::filesystem::path(base_directory_) / std::filesystem::path(origin).parent_path();
  }
  return (dir / path).lexically_normal().string();
}

}  // namespace semex
