#include "semex/sim/colour.hpp"

#include "semex/core/config/config_reader.hpp"

namespace semex {

void read_srgb_colour(ConfigReader& r, const char* key, Eigen::Vector3f& colour) {
  if (!r.has(key)) {
    r.skip(key);
    return;
  }
  Eigen::Vector3d rgb = Eigen::Vector3d::Zero();
  r.get(key, rgb);
  if (!rgb.allFinite() || rgb.minCoeff() < 0.0 || rgb.maxCoeff() > 255.0) {
    r.fail(key, "colour components must be in [0, 255]");
  }
  for (int i = 0; i < 3; ++i) colour[i] = srgb_to_linear(static_cast<float>(rgb[i] / 255.0));
}

}  // namespace semex
