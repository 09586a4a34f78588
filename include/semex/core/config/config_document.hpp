#pragma once
// The merged YAML configuration: a root file, the files it includes, and --set overrides,
// with the origin (file) of every key so errors can name it.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace semex {

class ConfigReader;

class ConfigDocument {
 public:
  ConfigDocument() = default;
  // Copies are deep: yaml-cpp nodes are handles, and a copy that shared its tree would see
  // the other's --set overrides.
  ConfigDocument(const ConfigDocument& other);
  ConfigDocument& operator=(const ConfigDocument& other);
  ConfigDocument(ConfigDocument&&) noexcept = default;
  ConfigDocument& operator=(ConfigDocument&&) noexcept = default;

  // Loads `root_file`. A top-level `include: [a.yaml, b/c.yaml]` (paths relative to the
  // including file) is loaded first, in order, and deep-merged: later files override earlier
  // ones, and the including file's own keys override all its includes. Include cycles and
  // missing files are ConfigErrors naming the file.
  [[nodiscard]] static ConfigDocument load(const std::filesystem::path& root_file);
  // From YAML text, for tests and embedded defaults; `origin` names it in messages.
  [[nodiscard]] static ConfigDocument from_string(const std::string& yaml, std::string origin);

  // Applies `a.b.c=value` (value parsed as YAML, so lists like [1,2] work; sequence items
  // are addressed by index, e.g. scene.objects.2.class=vessel). The key's origin becomes
  // "--set a.b.c". A malformed assignment is a ConfigError.
  void set(std::string_view assignment);
  void set_all(const std::vector<std::string>& assignments);

  // A reader over the whole document; every key it does not consume is reported as
  // unknown by ConfigReader::finish().
  [[nodiscard]] ConfigReader reader() const;

  // Directory of the root file: relative paths inside the config (mesh files, models)
  // resolve against it.
  [[nodiscard]] const std::filesystem::path& base_directory() const { return base_dir_; }
  // The merged document as YAML text (written beside results so a run can be repeated).
  [[nodiscard]] std::string dump() const;

 private:
  YAML::Node root_;
  std::shared_ptr<std::map<std::string, std::string>> origins_ =
      std::make_shared<std::map<std::string, std::string>>();
  std::filesystem::path base_dir_;
};

}  // namespace semex
