#include "semex/core/class_set.hpp"

#include <set>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"

namespace semex {

ClassSet::ClassSet(std::vector<SemanticClass> classes) : classes_(std::move(classes)) {
  check_field(classes_.size() >= 2 && classes_.size() <= 16, "classes",
              "need between 2 and 16 classes, got " + std::to_string(classes_.size()));
  std::set<std::string> names;
  for (std::size_t i = 0; i < classes_.size(); ++i) {
    check_field(classes_[i].id == static_cast<int>(i), "classes",
                "ids must be 0, 1, 2, ... in order; entry " + std::to_string(i) + " has id " +
                    std::to_string(classes_[i].id));
    check_field(!classes_[i].name.empty(), "classes", "every class needs a name");
    check_field(names.insert(classes_[i].name).second, "classes",
                "duplicate class name '" + classes_[i].name + "'");
  }
}

ClassSet ClassSet::from_config(const ConfigReader& root) {
  std::vector<SemanticClass> classes;
  for (const auto& item : root.items("classes")) {
    ConfigReader r = item;
    SemanticClass c;
    std::vector<int> rgb{128, 128, 128};
    r.require("id", c.id).require("name", c.name).get("colour", rgb);
    r.finish();
    if (rgb.size() != 3) r.fail("colour", "expected [r, g, b]");
    for (int v : rgb) {
      if (v < 0 || v > 255) r.fail("colour", "components must be in [0, 255]");
    }
    c.colour_bgr = cv::Vec3b(static_cast<uchar>(rgb[2]), static_cast<uchar>(rgb[1]),
                             static_cast<uchar>(rgb[0]));
    classes.push_back(c);
  }
  try {
    return ClassSet(std::move(classes));
  } catch (const InvalidField& e) {
    root.fail("classes", e.what());
  }
}

ClassSet ClassSet::shipyard_default() {
  return ClassSet({{0, "sky", {235, 206, 135}},
                   {1, "floor", {128, 128, 128}},
                   {2, "vessel", {40, 40, 220}},
                   {3, "harbor_wall", {60, 180, 60}},
                   {4, "unknown", {0, 200, 230}}});
}

std::optional<int> ClassSet::find(const std::string& name) const {
  for (const auto& c : classes_) {
    if (c.name == name) return c.id;
  }
  return std::nullopt;
}

cv::Mat ClassSet::colourise(const cv::Mat& labels) const {
  CV_Assert(labels.type() == CV_8UC1);
  cv::Mat out(labels.size(), CV_8UC3);
  for (int v = 0; v < labels.rows; ++v) {
    const auto* in = labels.ptr<uchar>(v);
    auto* o = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < labels.cols; ++u) {
      o[u] = in[u] < classes_.size() ? classes_[in[u]].colour_bgr : cv::Vec3b(255, 0, 255);
    }
  }
  return out;
}

}  // namespace semex
