#include "semex/sim/waypoint_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "semex/core/errors.hpp"
#include "support/temp_dir.hpp"

namespace semex {
namespace {

namespace fs = std::filesystem;

double deg_to_rad(double d) { return d * std::numbers::pi / 180.0; }

// A fresh directory per test and process: other build trees may run this suite at the
// same time.
class WaypointFileTest : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  // The message of the IoError read_waypoint_file throws for `text`, or "" if none.
  std::string error_for(const std::string& text) const {
    const fs::path p = write("bad.txt", text);
    try {
      (void)read_waypoint_file(p);
    } catch (const IoError& e) {
      return e.what();
    }
    return "";
  }

  std::string location(int line) const {
    return (dir_ / "bad.txt").string() + ":" + std::to_string(line) + ":";
  }

  test::TempDir temp_;  // removed with everything in it after the test
  const std::filesystem::path dir_ = temp_.path();
};

TEST_F(WaypointFileTest, ParsesCommentsCommasAndBlankLines) {
  const fs::path p = write("path.txt",
                           "# survey\n"
                           "\n"
                           "1, 2, 3, 90\n"
                           "   4 5 6 -45   # trailing comment\n"
                           "\t7,8,9,180\r\n"
                           "   \t  \n"
                           "+1e1 -2.5 0.125 0  \n"
                           "0,0,0,720");  // no final newline; yaw not wrapped by the reader
  const auto w = read_waypoint_file(p);
  ASSERT_EQ(w.size(), 5u);
  EXPECT_EQ(w[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ(w[0].yaw, std::numbers::pi / 2.0);
  EXPECT_EQ(w[1].position, Eigen::Vector3d(4, 5, 6));
  EXPECT_DOUBLE_EQ(w[1].yaw, -std::numbers::pi / 4.0);
  EXPECT_EQ(w[2].position, Eigen::Vector3d(7, 8, 9));
  EXPECT_DOUBLE_EQ(w[2].yaw, std::numbers::pi);
  EXPECT_EQ(w[3].position, Eigen::Vector3d(10, -2.5, 0.125));
  EXPECT_EQ(w[3].yaw, 0.0);
  EXPECT_DOUBLE_EQ(w[4].yaw, 4.0 * std::numbers::pi);
}

TEST_F(WaypointFileTest, AcceptsUtf8ByteOrderMark) {
  const auto w = read_waypoint_file(write("bom.txt",
                                          "\xEF\xBB\xBF"
                                          "1 2 3 0\n"));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].position, Eigen::Vector3d(1, 2, 3));
}

TEST_F(WaypointFileTest, WrongFieldCountNamesFileAndLine) {
  EXPECT_NE(error_for("# header\n1 2 3 0\n1 2 3\n").find(location(3)), std::string::npos);
  EXPECT_NE(error_for("1 2 3 4 5\n").find(location(1)), std::string::npos);
  EXPECT_NE(error_for("1 2 3 4 5\n").find("found 5"), std::string::npos);
  EXPECT_NE(error_for("\n\n1,2,3,4,\n").find(location(3)), std::string::npos);
}

TEST_F(WaypointFileTest, UnparsableNumberNamesFileAndLine) {
  const std::string e = error_for("1 2 3 0\n1 two 3 0\n");
  EXPECT_NE(e.find(location(2)), std::string::npos) << e;
  EXPECT_NE(e.find("'two'"), std::string::npos) << e;
  EXPECT_NE(e.find("(y)"), std::string::npos) << e;
  EXPECT_NE(error_for("1,,2,3\n").find(location(1)), std::string::npos);
  EXPECT_NE(error_for("1 2 3 4deg\n").find(location(1)), std::string::npos);
  EXPECT_NE(error_for("1 2 3e999 0\n").find("out of range"), std::string::npos);
}

TEST_F(WaypointFileTest, NonFiniteNumberNamesFileAndLine) {
  const std::string e = error_for("1 2 3 0\n\n1 2 nan 0\n");
  EXPECT_NE(e.find(location(3)), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
  EXPECT_NE(error_for("inf 0 0 0\n").find(location(1)), std::string::npos);
  EXPECT_NE(error_for("0 0 0 -inf\n").find(location(1)), std::string::npos);
}

TEST_F(WaypointFileTest, FileWithoutWaypointsIsAnError) {
  const std::string e = error_for("# nothing here\n\n   \n");
  EXPECT_NE(e.find((dir_ / "bad.txt").string()), std::string::npos) << e;
  EXPECT_NE(e.find("no waypoints"), std::string::npos) << e;
  EXPECT_NE(error_for("").find("no waypoints"), std::string::npos);
}

TEST_F(WaypointFileTest, MissingFileOrDirectoryIsIoErrorNamingIt) {
  const fs::path missing = dir_ / "missing.txt";
  try {
    (void)read_waypoint_file(missing);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)read_waypoint_file(dir_), IoError);
}

TEST_F(WaypointFileTest, WriteThenReadRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  std::vector<Waypoint> in;
  for (int i = 0; i < 20; ++i) {
    in.push_back(Waypoint{Eigen::Vector3d(u(rng), u(rng), u(rng)), deg_to_rad(u(rng) * 1.8)});
  }
  in.push_back(Waypoint{Eigen::Vector3d(0.1, -0.0, 1e-300), 0.0});
  const fs::path p = dir_ / "out.txt";
  write_waypoint_file(p, in);
  EXPECT_FALSE(fs::exists(dir_ / "out.txt.tmp"));
  const auto out = read_waypoint_file(p);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].position, in[i].position) << i;  // shortest round-trip digits
    EXPECT_NEAR(out[i].yaw, in[i].yaw, 1e-12) << i;   // degrees <-> radians rounding
  }
  // Overwriting replaces the file.
  write_waypoint_file(p, {in[0]});
  EXPECT_EQ(read_waypoint_file(p).size(), 1u);
}

TEST_F(WaypointFileTest, WriteRejectsNonFiniteAndUnwritablePath) {
  const fs::path p = dir_ / "out.txt";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  try {
    write_waypoint_file(p, {Waypoint{}, Waypoint{Eigen::Vector3d(0, nan, 0), 0.0}});
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint 1"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_THROW(write_waypoint_file(dir_ / "no_such_dir" / "out.txt", {Waypoint{}}), IoError);
}

TEST(ParsePoseArgument, ParsesCommaSeparatedPose) {
  const Waypoint w = parse_pose_argument("1.5,0,2,-90");
  EXPECT_EQ(w.position, Eigen::Vector3d(1.5, 0, 2));
  EXPECT_DOUBLE_EQ(w.yaw, -std::numbers::pi / 2.0);
  const Waypoint spaced = parse_pose_argument(" 1 , -2 , 3.25 , 45 ");
  EXPECT_EQ(spaced.position, Eigen::Vector3d(1, -2, 3.25));
  EXPECT_DOUBLE_EQ(spaced.yaw, std::numbers::pi / 4.0);
}

TEST(ParsePoseArgument, RejectsBadInputWithClearMessage) {
  const auto message = [](std::string_view text) -> std::string {
    try {
      (void)parse_pose_argument(text);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  const std::string count = message("1,2,3");
  EXPECT_NE(count.find("'1,2,3'"), std::string::npos) << count;
  EXPECT_NE(count.find("found 3"), std::string::npos) << count;
  EXPECT_NE(count.find("x,y,z,yaw_deg"), std::string::npos) << count;
  EXPECT_NE(message("1,2,x,4").find("(z)"), std::string::npos);
  EXPECT_NE(message("1,2,3,nan").find("not finite"), std::string::npos);
  EXPECT_NE(message("").find("found 0"), std::string::npos);
  EXPECT_NE(message("1,2,3,4,5").find("found 5"), std::string::npos);
  EXPECT_NE(message("1,,3,4").find("empty field"), std::string::npos);
}

}  // namespace
}  // namespace semex
