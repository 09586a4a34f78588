#include "semex/core/config/config_document.hpp"

#include <charconv>
#include <fstream>
#include <set>
#include <sstream>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"

namespace semex {
namespace {

using Origins = std::map<std::string, std::string>;

std::string join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

// Records `origin` for `path` and every key below it.
void record_origins(const YAML::Node& node, const std::string& path, const std::string& origin,
                    Origins& origins) {
  if (!path.empty()) origins[path] = origin;
  if (node.IsMap()) {
    for (const auto& kv : node) {
      record_origins(kv.second, join(path, kv.first.as<std::string>()), origin, origins);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      record_origins(node[i], join(path, std::to_string(i)), origin, origins);
    }
  }
}

// Deep merge: maps merge key by key, anything else replaces the destination.
void merge_into(YAML::Node dst, const YAML::Node& src) {
  for (const auto& kv : src) {
    const auto key = kv.first.as<std::string>();
    if (kv.second.IsMap() && dst[key] && dst[key].IsMap()) {
      merge_into(dst[key], kv.second);
    } else {
      dst[key] = YAML::Clone(kv.second);
    }
  }
}

// yaml-cpp keeps both entries of a repeated map key, and which one a lookup sees differs
// between nested and top-level maps, so a repeated key is an error naming file and line.
void reject_duplicate_keys(const YAML::Node& node, const std::string& path,
                           const std::string& origin) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const auto key = kv.first.as<std::string>();
      if (!seen.insert(key).second) {
        throw ConfigError(origin + ":" + std::to_string(kv.first.Mark().line + 1) + ": " +
                          join(path, key) + ": key given twice");
      }
      reject_duplicate_keys(kv.second, join(path, key), origin);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      reject_duplicate_keys(node[i], join(path, std::to_string(i)), origin);
    }
  }
}

YAML::Node parse_file(const std::filesystem::path& file) {
  // An ifstream opens a directory and fails on its first read, outside YAML's exceptions.
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    throw ConfigError(file.string() + ": is a directory, not a config file");
  }
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot open config file");
  try {
    YAML::Node node = YAML::Load(in);
    if (node.IsNull()) return YAML::Node(YAML::NodeType::Map);
    if (!node.IsMap()) throw ConfigError(file.string() + ": top level must be a map of keys");
    reject_duplicate_keys(node, "", file.string());
    return node;
  } catch (const YAML::Exception& e) {
    throw ConfigError(file.string() + ":" + std::to_string(e.mark.line + 1) +
                      ": YAML syntax error: " + e.msg);
  }
}

// Loads `file` with its includes into `root`, recording origins. `stack` detects cycles.
void load_recursive(const std::filesystem::path& file, YAML::Node& root, Origins& origins,
                    std::vector<std::filesystem::path>& stack) {
  const auto canonical = std::filesystem::weakly_canonical(file);
  for (const auto& f : stack) {
    if (f == canonical) throw ConfigError(file.string() + ": include cycle");
  }
  stack.push_back(canonical);
  YAML::Node node = parse_file(file);
  // Files are named relative to the root file's directory (absolute paths on both sides,
  // so a relative root such as config/default.yaml still names every file).
  const std::string origin =
      stack.size() == 1 ? file.filename().string()
                        : canonical.lexically_relative(stack.front().parent_path()).string();
  if (YAML::Node includes = node["include"]) {
    if (!includes.IsSequence()) {
      throw ConfigError(origin + ": include: must be a list of file names");
    }
    for (std::size_t i = 0; i < includes.size(); ++i) {
      if (!includes[i].IsScalar()) {
        throw ConfigError(origin + ": include." + std::to_string(i) + ": must be a file name");
      }
      const auto included = file.parent_path() / includes[i].as<std::string>();
      if (!std::filesystem::exists(included)) {
        throw ConfigError(origin + ": include." + std::to_string(i) +
                          ": file not found: " + included.string());
      }
      load_recursive(included, root, origins, stack);
    }
    node.remove("include");
  }
  merge_into(root, node);
  record_origins(node, "", origin, origins);
  stack.pop_back();
}

std::vector<std::string> split_path(std::string_view path) {
  std::vector<std::string> parts;
  std::string current;
  for (char c : path) {
    if (c == '.') {
      parts.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  parts.push_back(current);
  return parts;
}

}  // namespace

ConfigDocument::ConfigDocument(const ConfigDocument& other)
    : root_(YAML::Clone(other.root_)),
      origins_(std::make_shared<Origins>(*other.origins_)),
      base_dir_(other.base_dir_) {}

ConfigDocument& ConfigDocument::operator=(const ConfigDocument& other) {
  if (this != &other) *this = ConfigDocument(other);
  return *this;
}

ConfigDocument ConfigDocument::load(const std::filesystem::path& root_file) {
  if (!std::filesystem::exists(root_file)) {
    throw ConfigError(root_file.string() + ": config file not found");
  }
  ConfigDocument doc;
  doc.root_ = YAML::Node(YAML::NodeType::Map);
  doc.base_dir_ = std::filesystem::absolute(root_file).parent_path();
  std::vector<std::filesystem::path> stack;
  load_recursive(root_file, doc.root_, *doc.origins_, stack);
  // A key no file sets is named by the root file (ConfigReader::origin_of).
  doc.origins_->emplace("", root_file.filename().string());
  return doc;
}

ConfigDocument ConfigDocument::from_string(const std::string& yaml, std::string origin) {
  ConfigDocument doc;
  try {
    doc.root_ = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) +
                      ": YAML syntax error: " + e.msg);
  }
  if (doc.root_.IsNull()) doc.root_ = YAML::Node(YAML::NodeType::Map);
  if (!doc.root_.IsMap()) throw ConfigError(origin + ": top level must be a map of keys");
  reject_duplicate_keys(doc.root_, "", origin);
  doc.base_dir_ = std::filesystem::current_path();
  record_origins(doc.root_, "", origin, *doc.origins_);
  doc.origins_->emplace("", origin);
  return doc;
}

void ConfigDocument::set(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw ConfigError("--set " + std::string(assignment) + ": expected key.path=value");
  }
  const std::string key(assignment.substr(0, eq));
  const std::string text(assignment.substr(eq + 1));
  if (text.find_first_not_of(" \t") == std::string::npos) {
    // YAML reads an empty value as null, which would silently restore the code default.
    throw ConfigError("--set " + key + ": empty value");
  }
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + key + ": cannot parse value '" + text + "': " + e.msg);
  }
  const auto parts = split_path(key);
  YAML::Node node = root_;
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const auto& part = parts[i];
    if (part.empty()) throw ConfigError("--set " + key + ": empty key segment");
    const bool last = i + 1 == parts.size();
    if (node.IsSequence()) {
      std::size_t index = 0;
      const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), index);
      if (ec != std::errc() || ptr != part.data() + part.size() || index >= node.size()) {
        throw ConfigError("--set " + key + ": " + join(walked, part) +
                          " is not an index of the list " + walked + " (size " +
                          std::to_string(node.size()) + ")");
      }
      if (last) {
        node[index] = value;
      } else {
        node.reset(node[index]);
      }
    } else {
      if (!node.IsMap() && !node.IsNull()) {
        throw ConfigError("--set " + key + ": " + walked + " holds a value, not a map");
      }
      if (last) {
        node[part] = value;
      } else {
        const YAML::Node& view = node;  // const lookup: does not create the key
        if (!view[part] || !view[part].IsDefined() || view[part].IsNull()) {
          node[part] = YAML::Node(YAML::NodeType::Map);
          // A map that only this assignment created comes from it, not from a file.
          (*origins_)[join(walked, part)] = "--set " + key;
        }
        YAML::Node next = node[part];
        node.reset(next);
      }
    }
    walked = join(walked, part);
  }
  record_origins(value, key, "--set " + key, *origins_);
  (*origins_)[key] = "--set " + key;
}

void ConfigDocument::set_all(const std::vector<std::string>& assignments) {
  for (const auto& a : assignments) set(a);
}

ConfigReader ConfigDocument::reader() const {
  return ConfigReader(root_, "", origins_, base_dir_.string());
}

std::string ConfigDocument::dump() const {
  YAML::Emitter out;
  out << root_;
  return out.c_str();
}

}  // namespace semex
