#pragma once
// The semantic classes (config/classes.yaml): id, name, display colour.

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace semex {

class ConfigReader;

struct SemanticClass {
  int id = 0;
  std::string name;
  cv::Vec3b colour_bgr;  // written as RGB in YAML, stored in OpenCV's BGR order
};

class ClassSet {
 public:
  ClassSet() = default;
  explicit ClassSet(std::vector<SemanticClass> classes);  // throws InvalidField
  // Reads the `classes` list: ids must be 0..K-1 in order, names unique, K in [2, 16].
  [[nodiscard]] static ClassSet from_config(const ConfigReader& root);
  // The default five: sky, floor, vessel, harbor_wall, unknown.
  [[nodiscard]] static ClassSet shipyard_default();

  [[nodiscard]] int size() const { return static_cast<int>(classes_.size()); }
  [[nodiscard]] const SemanticClass& at(int id) const { return classes_.at(id); }
  [[nodiscard]] std::optional<int> find(const std::string& name) const;
  [[nodiscard]] const std::vector<SemanticClass>& all() const { return classes_; }
  // CV_8UC1 ids -> CV_8UC3 class colours (ids outside the set become magenta).
  [[nodiscard]] cv::Mat colourise(const cv::Mat& labels) const;

 private:
  std::vector<SemanticClass> classes_;
};

}  // namespace semex
