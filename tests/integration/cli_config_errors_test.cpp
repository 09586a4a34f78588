// The real `semex` binary: configuration and usage errors exit with status 2 and name the
// key path or file; --help exits 0; `render` writes its four images at the camera's size.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <system_error>

#include "support/temp_dir.hpp"

namespace {

struct RunResult {
  int exit_status = -1;  // WEXITSTATUS, or -1 when the process did not exit normally
  std::string output;    // stdout and stderr together
};

// Single-quotes `s` for /bin/sh.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

// Runs `semex <args>` (args already quoted where needed) in `cwd` (empty: this directory).
RunResult run_semex(const std::string& args, const std::filesystem::path& cwd = {}) {
  std::string command;
  if (!cwd.empty()) command = "cd " + quoted(cwd.string()) + " && ";
  command += quoted(SEMEX_CLI_PATH) + " " + args + " 2>&1";
  RunResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    ADD_FAILURE() << "popen failed for " << command;
    return result;
  }
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  if (status != -1 && WIFEXITED(status)) result.exit_status = WEXITSTATUS(status);
  return result;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class CliConfigErrorsTest : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& relative, const std::string& text) const {
    const auto file = dir_ / relative;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file) << text;
    return file;
  }

  // `render` into dir_/out with the default configuration plus `extra` arguments.
  RunResult render(const std::string& extra) const {
    return run_semex("render --out " + quoted((dir_ / "out").string()) + " " + extra);
  }

  semex::test::TempDir temp_;  // removed with everything in it after the test
  const std::filesystem::path dir_ = temp_.path();
};

TEST_F(CliConfigErrorsTest, HelpExitsZeroAndListsTheSubcommands) {
  const RunResult r = run_semex("--help");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "render")) << r.output;
  EXPECT_TRUE(contains(r.output, "record")) << r.output;
  EXPECT_TRUE(contains(r.output, "--set")) << r.output;
}

TEST_F(CliConfigErrorsTest, UnknownSubcommandExitsTwo) {
  const RunResult r = run_semex("frobnicate");
  EXPECT_EQ(r.exit_status, 2) << r.output;
}

TEST_F(CliConfigErrorsTest, UnknownSubcommandIsNamedInTheMessage) {
  const RunResult r = run_semex("frobnicate");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "frobnicate")) << r.output;
}

TEST_F(CliConfigErrorsTest, UnknownOptionExitsTwoAndIsNamed) {
  const RunResult r = run_semex("render --bogus");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--bogus")) << r.output;
}

TEST_F(CliConfigErrorsTest, NoSubcommandExitsTwo) {
  const RunResult r = run_semex("");
  EXPECT_EQ(r.exit_status, 2) << r.output;
}

TEST_F(CliConfigErrorsTest, OutOfRangeSetExitsTwoAndNamesTheKeyPath) {
  const RunResult r = render("--set camera.hfov_deg=500");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--set camera.hfov_deg: camera.hfov_deg: ")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / "rgb.png"));
}

TEST_F(CliConfigErrorsTest, UnknownSetKeyExitsTwoAndNamesTheKeyPath) {
  const RunResult r = render("--set camera.nonsense=1");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "camera.nonsense: unknown key")) << r.output;
}

TEST_F(CliConfigErrorsTest, MalformedSetExitsTwoAndNamesTheAssignment) {
  const RunResult r = render("--set camera.hfov_deg");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--set camera.hfov_deg: ")) << r.output;
}

TEST_F(CliConfigErrorsTest, MissingConfigFileExitsTwoAndNamesTheFile) {
  const RunResult r = render("--config /nonexistent.yaml");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "/nonexistent.yaml")) << r.output;
}

TEST_F(CliConfigErrorsTest, SyntaxErrorInConfigExitsTwoAndNamesFileAndLine) {
  const auto file = write("broken.yaml", "camera:\n  width: 512\n height: 288\n");
  const RunResult r = render("--config " + quoted(file.string()));
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "broken.yaml:3: ")) << r.output;
}

TEST_F(CliConfigErrorsTest, OutOfRangeValueInAConfigFileNamesFileAndKeyPath) {
  write("camera.yaml", "camera: {hfov_deg: 200}\n");
  const auto root =
      write("root.yaml", "include: [" SEMEX_SOURCE_DIR "/config/default.yaml, camera.yaml]\n");
  const RunResult r = render("--config " + quoted(root.string()));
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "camera.yaml: camera.hfov_deg: ")) << r.output;
}

TEST_F(CliConfigErrorsTest, RelativeConfigPathStillNamesTheFileInErrors) {
  write("conf/camera.yaml", "camera: {hfov_deg: 200}\n");
  write("conf/root.yaml", "include: [" SEMEX_SOURCE_DIR "/config/default.yaml, camera.yaml]\n");
  const RunResult r = run_semex("render --config conf/root.yaml --out out", dir_);
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "camera.yaml: camera.hfov_deg: ")) << r.output;
}

TEST_F(CliConfigErrorsTest, RenderWritesTheFourImagesAtTheCameraSize) {
  const RunResult r =
      render("--set camera.width=96 --set camera.height=64 --set camera.hfov_deg=80");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const auto out = dir_ / "out";
  const cv::Mat rgb = cv::imread((out / "rgb.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat depth = cv::imread((out / "depth.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat depth16 = cv::imread((out / "depth16.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat labels = cv::imread((out / "labels.png").string(), cv::IMREAD_UNCHANGED);
  for (const cv::Mat* image : {&rgb, &depth, &depth16, &labels}) {
    ASSERT_FALSE(image->empty());
    EXPECT_EQ(image->cols, 96);
    EXPECT_EQ(image->rows, 64);
  }
  EXPECT_EQ(rgb.type(), CV_8UC3);
  EXPECT_EQ(depth16.type(), CV_16UC1);
  EXPECT_EQ(labels.type(), CV_8UC3);
  // The default viewpoint looks at the vessel and the dock: some pixels have depth.
  EXPECT_GT(cv::countNonZero(depth16), 0);
}

TEST_F(CliConfigErrorsTest, RenderWithTheDefaultConfigUsesItsCameraSize) {
  const RunResult r = render("");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const cv::Mat rgb = cv::imread((dir_ / "out" / "rgb.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat depth16 = cv::imread((dir_ / "out" / "depth16.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(rgb.empty());
  ASSERT_FALSE(depth16.empty());
  EXPECT_EQ(rgb.type(), CV_8UC3);
  EXPECT_EQ(depth16.type(), CV_16UC1);
  EXPECT_EQ(rgb.size(), cv::Size(512, 288));  // config/camera.yaml
  EXPECT_EQ(depth16.size(), cv::Size(512, 288));
  for (const char* name : {"depth.png", "labels.png"}) {
    const cv::Mat image = cv::imread((dir_ / "out" / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(image.empty()) << name;
    EXPECT_EQ(image.size(), cv::Size(512, 288)) << name;
  }
}

}  // namespace

// An --out that names a file is a failure (status 1) whose message names that path, for the
// commands that create their output directory themselves and for those that prepare it.
TEST(CliOutputDirectory, AnOutThatIsAFileIsNamedInAClearError) {
  const semex::test::TempDir temp;
  const std::filesystem::path file = temp.path() / "a_file";
  std::ofstream(file) << "not a directory\n";
  const std::filesystem::path waypoints = temp.path() / "waypoints.txt";
  std::ofstream(waypoints) << "30 4 3 90\n31 4 3 90\n";
  const std::string small =
      "--set camera.width=64 --set camera.height=36 --set segmentation.backend=oracle ";
  const std::string out = " --out " + quoted(file.string());
  for (const std::string& command :
       {std::string("render"), std::string("dataset --count 1"),
        "record --waypoints " + quoted(waypoints.string()), std::string("eval-seg --count 1"),
        std::string("run --iterations 1")}) {
    const RunResult r = run_semex(small + command + out);
    EXPECT_EQ(r.exit_status, 1) << command << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, file.string())) << command << "\n" << r.output;
    EXPECT_FALSE(contains(r.output, "unexpected error")) << command << "\n" << r.output;
  }
}
