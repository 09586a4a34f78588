// `semex render` with no pose: the default viewpoint must show the vessel, the floor and a
// harbor wall (the README's picture).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "pipeline/app_config.hpp"

namespace semex {
namespace {

namespace fs = std::filesystem;

TEST(RenderCommand, DefaultViewpointShowsVesselFloorAndHarborWall) {
  const fs::path out = fs::temp_directory_path() / ("semex_render_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd =
      std::string(SEMEX_CLI_PATH) + " render --out " + out.string() + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);

  const auto config = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml", {});
  const cv::Mat labels = cv::imread((out / "labels.png").string(), cv::IMREAD_COLOR);
  ASSERT_EQ(labels.cols, config.camera.width);
  ASSERT_EQ(labels.rows, config.camera.height);
  const double pixels = static_cast<double>(labels.total());
  for (const char* name : {"vessel", "floor", "harbor_wall", "sky"}) {
    const cv::Vec3b colour = config.classes.at(*config.classes.find(name)).colour_bgr;
    cv::Mat mask;
    cv::inRange(labels, colour, colour, mask);
    EXPECT_GT(cv::countNonZero(mask) / pixels, 0.05) << name;
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace semex
