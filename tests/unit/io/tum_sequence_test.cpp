#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "semex/core/errors.hpp"
#include "semex/io/tum_sequence_reader.hpp"
#include "semex/io/tum_sequence_writer.hpp"

namespace semex {
namespace {

// TUM-like Unix stamps: 6 decimals use all of a double's precision.
constexpr double kBaseStamp = 1305031102.0;

Frame make_frame(std::uint64_t id, double stamp, const PinholeCamera& c, std::uint64_t seed) {
  cv::RNG rng(seed);
  Frame f;
  f.id = id;
  f.stamp = stamp;
  f.bgr.create(c.height, c.width, CV_8UC3);
  rng.fill(f.bgr, cv::RNG::UNIFORM, 0, 256);
  f.depth.create(c.height, c.width, CV_32FC1);
  rng.fill(f.depth, cv::RNG::UNIFORM, 0.3, 10.0);
  for (int k = 0; k < 20; ++k) {
    f.depth.at<float>(rng.uniform(0, c.height), rng.uniform(0, c.width)) =
        k % 2 ? 0.0f : std::numeric_limits<float>::quiet_NaN();
  }
  f.labels.create(c.height, c.width, CV_8UC1);
  rng.fill(f.labels, cv::RNG::UNIFORM, 0, 5);
  // One draw per statement: the order of evaluation of function arguments is unspecified.
  Eigen::Vector4d q;
  for (int k = 0; k < 4; ++k) q[k] = rng.uniform(-1.0, 1.0);
  f.T_W_C.linear() = Eigen::Quaterniond(q).normalized().toRotationMatrix();
  const double x = rng.uniform(-70.0, 70.0);
  const double y = rng.uniform(-15.0, 15.0);
  const double z = rng.uniform(0.0, 8.0);
  f.T_W_C.translation() = Eigen::Vector3d(x, y, z);
  return f;
}

// What reading back a written depth gives: metres quantised to 1/5000, no return as 0.
cv::Mat quantised(const cv::Mat& depth) {
  cv::Mat out(depth.size(), CV_32FC1);
  for (int i = 0; i < depth.rows * depth.cols; ++i) {
    const float d = depth.at<float>(i);
    out.at<float>(i) =
        std::isfinite(d) && d > 0.0f ? static_cast<float>(std::lround(d * 5000.0) / 5000.0) : 0.0f;
  }
  return out;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

class TumSequenceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = std::filesystem::temp_directory_path() /
            ("semex_io_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(root_);
    dir_ = root_ / "sequence";  // the writer creates it
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }

  // Writes frames at kBaseStamp + 0.1 i and returns them.
  std::vector<Frame> write_sequence(int n, TumWriteOptions options = {}) {
    std::vector<Frame> frames;
    TumSequenceWriter writer(dir_, camera_, options);
    for (int i = 0; i < n; ++i) {
      frames.push_back(make_frame(i, kBaseStamp + 0.1 * i, camera_, 100 + i));
      writer.write(frames.back());
    }
    writer.close();
    return frames;
  }

  static void write_file(const std::filesystem::path& file, const std::string& text) {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
  }
  static std::string read_file(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  PinholeCamera camera_ = PinholeCamera::from_hfov(32, 24, 90.0, 0.3, 10.0);
  std::filesystem::path root_;
  std::filesystem::path dir_;
};

TEST_F(TumSequenceTest, RoundTripGivesIdenticalImagesAndPoses) {
  const auto frames = write_sequence(5);
  const auto reader = TumSequenceReader::open(dir_);
  ASSERT_EQ(reader.size(), 5u);
  EXPECT_TRUE(reader.has_labels());
  EXPECT_EQ(reader.skipped_frames(), 0u);
  EXPECT_EQ(reader.stats().rgb_entries, 5u);
  EXPECT_EQ(reader.camera().width, camera_.width);
  EXPECT_EQ(reader.camera().fx, camera_.fx);
  EXPECT_EQ(reader.camera().cy, camera_.cy);
  EXPECT_EQ(reader.camera().max_range, camera_.max_range);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto f = reader.read(i);
    EXPECT_EQ(f->id, i);
    EXPECT_NEAR(f->stamp, frames[i].stamp, 1e-6);
    EXPECT_TRUE(identical(f->bgr, frames[i].bgr)) << "frame " << i;
    EXPECT_TRUE(identical(f->labels, frames[i].labels)) << "frame " << i;
    EXPECT_TRUE(identical(f->depth, quantised(frames[i].depth))) << "frame " << i;
    EXPECT_LT((f->T_W_C.matrix() - frames[i].T_W_C.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST_F(TumSequenceTest, SecondWriteReadCycleGivesExactlyTheSameDepth) {
  write_sequence(3);
  const auto first = TumSequenceReader::open(dir_);
  const auto second_dir = root_ / "second";
  {
    TumSequenceWriter writer(second_dir, first.camera());
    for (std::size_t i = 0; i < first.size(); ++i) writer.write(*first.read(i));
  }  // the destructor closes
  const auto second = TumSequenceReader::open(second_dir);
  ASSERT_EQ(second.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    const auto a = first.read(i);
    const auto b = second.read(i);
    EXPECT_TRUE(identical(a->depth, b->depth)) << "frame " << i;
    EXPECT_TRUE(identical(a->bgr, b->bgr)) << "frame " << i;
    EXPECT_EQ(a->stamp, b->stamp);
    EXPECT_LT((a->T_W_C.matrix() - b->T_W_C.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST_F(TumSequenceTest, SequenceWithoutLabelsReadsBackWithoutLabels) {
  TumWriteOptions options;
  options.write_labels = false;
  write_sequence(2, options);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "labels.txt"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "labels"));
  const auto reader = TumSequenceReader::open(dir_);
  ASSERT_EQ(reader.size(), 2u);
  EXPECT_FALSE(reader.has_labels());
  EXPECT_TRUE(reader.read(1)->labels.empty());
}

TEST_F(TumSequenceTest, AssociatesDepthStampsOffsetWithinTolerance) {
  const auto frames = write_sequence(4);
  // Depth 10 ms after rgb, as from a real camera, except frame 2's, 50 ms after (no partner).
  std::string depth_txt = "# depth maps\n";
  const double offsets[] = {0.01, 0.01, 0.05, 0.01};
  for (int i = 0; i < 4; ++i) {
    char line[128];
    std::snprintf(line, sizeof line, "%.6f depth/%.6f.png\n", kBaseStamp + 0.1 * i + offsets[i],
                  kBaseStamp + 0.1 * i);
    depth_txt += line;
  }
  write_file(dir_ / "depth.txt", depth_txt);

  const auto reader = TumSequenceReader::open(dir_);
  ASSERT_EQ(reader.size(), 3u);
  EXPECT_EQ(reader.stats().skipped_no_depth, 1u);
  EXPECT_NEAR(reader.stamp(2), frames[3].stamp, 1e-6);
  EXPECT_TRUE(identical(reader.read(2)->depth, quantised(frames[3].depth)));

  // The tolerance is an option: at 5 ms no depth image is close enough.
  TumReadOptions strict;
  strict.max_time_difference = 0.005;
  const auto strict_reader = TumSequenceReader::open(dir_, strict);
  EXPECT_EQ(strict_reader.size(), 0u);
  EXPECT_EQ(strict_reader.stats().skipped_no_depth, 4u);
}

TEST_F(TumSequenceTest, InterpolatesPoseBetweenGroundtruthEntries) {
  write_sequence(1);  // frame at kBaseStamp
  // Poses 1 s before and after the frame: at the frame, halfway (hand-computed).
  write_file(dir_ / "groundtruth.txt",
             "# timestamp tx ty tz qx qy qz qw\n"
             "1305031101.000000 0 0 0 0 0 0 1\n"
             "1305031103.000000 2 4 -6 0 0 0.70710678118654757 0.70710678118654757\n");
  const auto reader = TumSequenceReader::open(dir_);
  ASSERT_EQ(reader.size(), 1u);
  const auto f = reader.read(0);
  EXPECT_LT((f->T_W_C.translation() - Eigen::Vector3d(1, 2, -3)).norm(), 1e-9);
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(M_PI / 4.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((f->T_W_C.linear() - expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((reader.pose(0).matrix() - f->T_W_C.matrix()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST_F(TumSequenceTest, SkipsFramesOutsideGroundtruthSpanAndCountsThem) {
  const auto frames = write_sequence(3);
  // Keep only the first two poses: frame 2 lies 0.1 s after the last one.
  const std::string gt = read_file(dir_ / "groundtruth.txt");
  write_file(dir_ / "groundtruth.txt", gt.substr(0, gt.rfind('\n', gt.size() - 2) + 1));
  const auto reader = TumSequenceReader::open(dir_);
  EXPECT_EQ(reader.size(), 2u);
  EXPECT_EQ(reader.stats().skipped_no_pose, 1u);
  EXPECT_EQ(reader.skipped_frames(), 1u);
  // Within a wider tolerance it gets the last pose (no extrapolation).
  TumReadOptions wide;
  wide.max_time_difference = 0.15;
  const auto wide_reader = TumSequenceReader::open(dir_, wide);
  ASSERT_EQ(wide_reader.size(), 3u);
  EXPECT_LT((wide_reader.pose(2).matrix() - frames[1].T_W_C.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(TumSequenceTest, ReadsCompletePrefixOfInterruptedRecording) {
  write_sequence(3);
  // A crash while writing frame 3: its pose line is complete, its rgb line cut short.
  std::ofstream(dir_ / "groundtruth.txt", std::ios::app) << "1305031102.300000 1 2 3 0 0 0 1\n";
  std::ofstream(dir_ / "rgb.txt", std::ios::app) << "1305031102.300000 rgb/1305031";
  const auto reader = TumSequenceReader::open(dir_);
  EXPECT_EQ(reader.size(), 3u);
  EXPECT_EQ(reader.stats().dropped_unterminated_lines, 1u);
  EXPECT_EQ(reader.skipped_frames(), 0u);
}

TEST_F(TumSequenceTest, ReadsSequenceInTumDatasetStyle) {
  // As TUM publishes them (fr1/xyz's first stamps): rgb and depth at their own stamps, ground
  // truth at 100 Hz with 4 decimals and qw < 0, plus the calibration.yaml we require.
  std::filesystem::create_directories(dir_ / "rgb");
  std::filesystem::create_directories(dir_ / "depth");
  write_file(dir_ / "calibration.yaml",
             "camera_calibration:\n  width: 8\n  height: 6\n  fx: 5.0\n  fy: 5.0\n  cx: 3.5\n"
             "  cy: 2.5\n");
  const char* rgb_stamps[] = {"1305031102.175304", "1305031102.211214", "1305031102.243211"};
  const char* depth_stamps[] = {"1305031102.160407", "1305031102.194330", "1305031102.226738",
                                "1305031102.262886"};
  std::string rgb_txt =
      "# color images\n# file: 'rgbd_dataset_freiburg1_xyz.bag'\n"
      "# timestamp filename\n";
  for (const char* stamp : rgb_stamps) {
    rgb_txt += std::string(stamp) + " rgb/" + stamp + ".png\n";
    cv::imwrite((dir_ / "rgb" / (std::string(stamp) + ".png")).string(),
                cv::Mat(6, 8, CV_8UC3, cv::Scalar(1, 2, 3)));
  }
  std::string depth_txt = "# depth maps\n# timestamp filename\n";
  for (int i = 0; i < 4; ++i) {
    depth_txt += std::string(depth_stamps[i]) + " depth/" + depth_stamps[i] + ".png\n";
    // 1.0, 1.2, 1.4, 1.6 m, to see which depth image each frame got.
    cv::imwrite((dir_ / "depth" / (std::string(depth_stamps[i]) + ".png")).string(),
                cv::Mat(6, 8, CV_16UC1, cv::Scalar(5000 + 1000 * i)));
  }
  write_file(dir_ / "rgb.txt", rgb_txt);
  write_file(dir_ / "depth.txt", depth_txt);
  std::string gt = "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n";
  for (int k = 0; k <= 10; ++k) {  // tx = 1 + 10 (t - t0): 1 cm per 1 ms step of 10 ms
    char line[160];
    std::snprintf(line, sizeof line, "%.4f %.4f 0.6305 1.6380 0.6132 0.5962 -0.3311 -0.3986\n",
                  1305031102.17 + 0.01 * k, 1.0 + 0.1 * k);
    gt += line;
  }
  write_file(dir_ / "groundtruth.txt", gt);

  const auto reader = TumSequenceReader::open(dir_);
  ASSERT_EQ(reader.size(), 3u);
  EXPECT_FALSE(reader.has_labels());
  EXPECT_EQ(reader.skipped_frames(), 0u);
  // associate.py's answer: closest pairs first, each depth image once (1.2 m is left over).
  const float expected_depth[] = {1.0f, 1.4f, 1.6f};
  const Eigen::Quaterniond q = Eigen::Quaterniond(-0.3986, 0.6132, 0.5962, -0.3311).normalized();
  for (std::size_t i = 0; i < 3; ++i) {
    const auto f = reader.read(i);
    EXPECT_NEAR(f->stamp, std::stod(rgb_stamps[i]), 1e-6);
    EXPECT_FLOAT_EQ(f->depth.at<float>(3, 4), expected_depth[i]) << "frame " << i;
    const double tx = 1.0 + 10.0 * (f->stamp - 1305031102.17);
    // Stamps near 1.3e9 s resolve 2.4e-7 s; over 10 ms steps that is ~1e-6 in tx.
    EXPECT_NEAR(f->T_W_C.translation().x(), tx, 1e-5) << "frame " << i;
    EXPECT_LT((f->T_W_C.linear() - q.toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST_F(TumSequenceTest, WriterLeavesReadableSequenceWithoutClose) {
  {
    TumSequenceWriter writer(dir_, camera_);
    writer.write(make_frame(0, 1.0, camera_, 1));
    writer.write(make_frame(1, 1.1, camera_, 2));
    // Readable while still recording: every line is flushed.
    EXPECT_EQ(TumSequenceReader::open(dir_).size(), 2u);
    EXPECT_EQ(writer.frames_written(), 2u);
  }
  EXPECT_EQ(TumSequenceReader::open(dir_).size(), 2u);
}

TEST_F(TumSequenceTest, WriterRefusesDirectoryHoldingSequenceUnlessOverwrite) {
  write_sequence(3);
  try {
    TumSequenceWriter writer(dir_, camera_);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("already holds a sequence"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(TumSequenceReader::open(dir_).size(), 3u);  // untouched

  TumWriteOptions options;
  options.overwrite = true;
  options.write_labels = false;
  {
    TumSequenceWriter writer(dir_, camera_, options);
    writer.write(make_frame(0, 5.0, camera_, 9));
  }
  const auto reader = TumSequenceReader::open(dir_);
  EXPECT_EQ(reader.size(), 1u);
  EXPECT_FALSE(reader.has_labels());
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir_ / "rgb"),
                          std::filesystem::directory_iterator()),
            1);
}

TEST_F(TumSequenceTest, WriterAcceptsDirectoryWithoutSequenceAndClosesIdempotently) {
  std::filesystem::create_directories(dir_);
  std::ofstream(dir_ / "notes.md") << "not a sequence file\n";
  TumSequenceWriter writer(dir_, camera_);
  writer.close();
  writer.close();  // idempotent
  EXPECT_FALSE(writer.is_open());
  EXPECT_TRUE(std::filesystem::exists(dir_ / "notes.md"));
  EXPECT_EQ(TumSequenceReader::open(dir_).size(), 0u);
}

}  // namespace
}  // namespace semex
