// ReplaySource: frames in order with their ids, unreadable frames skipped, named and counted,
// real-time pacing never early, and a stop that ends a paced wait. GeneratorSource: ends at
// the generator's nullptr and honours stop.

#include "pipeline/frame_source.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "semex/core/errors.hpp"
#include "semex/io/tum_sequence_writer.hpp"
#include "support/temp_dir.hpp"

namespace semex::pipeline {
namespace {

namespace fs = std::filesystem;

const PinholeCamera kCamera = PinholeCamera::from_hfov(16, 12, 90.0, 0.3, 10.0);

Frame make_frame(std::uint64_t id, double stamp) {
  Frame f;
  f.id = id;
  f.stamp = stamp;
  f.bgr = cv::Mat(kCamera.height, kCamera.width, CV_8UC3, cv::Scalar(10, 20, 30));
  f.depth = cv::Mat(kCamera.height, kCamera.width, CV_32FC1, cv::Scalar(2.5));
  f.labels = cv::Mat(kCamera.height, kCamera.width, CV_8UC1, cv::Scalar(2));
  return f;
}

// n frames, 0.1 s apart, starting at 1 s.
void write_sequence(const fs::path& dir, int n, bool labels = true) {
  TumWriteOptions options;
  options.write_labels = labels;
  TumSequenceWriter writer(dir, kCamera, options);
  for (int i = 0; i < n; ++i) writer.write(make_frame(i, 1.0 + 0.1 * i));
  writer.close();
}

TEST(ReplaySourceTest, DeliversEveryFrameInOrderThenEnds) {
  const test::TempDir tmp;
  write_sequence(tmp.path() / "seq", 4);
  ReplaySource source(tmp.path() / "seq");
  EXPECT_EQ(source.size(), 4u);
  EXPECT_EQ(source.camera().width, kCamera.width);
  for (std::uint64_t i = 0; i < 4; ++i) {
    const auto f = source.next();
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(f->id, i);
    EXPECT_NEAR(f->stamp, 1.0 + 0.1 * i, 1e-9);
    EXPECT_GT(f->at(Stage::kCapture).started_ns, 0);
  }
  EXPECT_EQ(source.next(), nullptr);
  EXPECT_EQ(source.next(), nullptr);
  EXPECT_EQ(source.unreadable(), 0u);
}

TEST(ReplaySourceTest, SkipsAndCountsAnUnreadableFrame) {
  const test::TempDir tmp;
  write_sequence(tmp.path() / "seq", 4);
  std::ofstream(tmp.path() / "seq" / "rgb" / "1.100000.png", std::ios::binary | std::ios::trunc)
      << "\x89PNG\r\n\x1a\n truncated garbage";
  ReplaySource source(tmp.path() / "seq");
  std::vector<std::uint64_t> ids;
  while (auto f = source.next()) ids.push_back(f->id);
  EXPECT_EQ(ids, (std::vector<std::uint64_t>{0, 2, 3}));
  EXPECT_EQ(source.unreadable(), 1u);
}

TEST(ReplaySourceTest, RequiredLabelsMissingIsAnError) {
  const test::TempDir tmp;
  write_sequence(tmp.path() / "seq", 2, /*labels=*/false);
  ReplayOptions options;
  options.require_labels = true;
  EXPECT_THROW(ReplaySource(tmp.path() / "seq", options), IoError);
  options.require_labels = false;
  EXPECT_NO_THROW(ReplaySource(tmp.path() / "seq", options));
}

TEST(ReplaySourceTest, BadRateIsRejected) {
  const test::TempDir tmp;
  write_sequence(tmp.path() / "seq", 2);
  ReplayOptions options;
  for (const double rate : {0.0, 1e-12, -1.0, 1001.0}) {
    options.rate = rate;
    // 1e-12: each frame's due time in nanoseconds overflowed, and the replay ran flat out.
    EXPECT_THROW(ReplaySource(tmp.path() / "seq", options), InvalidField) << rate;
  }
  options.rate = kMinReplayRate;
  EXPECT_NO_THROW(ReplaySource(tmp.path() / "seq", options));
}

TEST(ReplaySourceTest, RealTimePacingIsNeverEarly) {
  const test::TempDir tmp;
  write_sequence(tmp.path() / "seq", 5);
  ReplayOptions options;
  options.pacing = ReplayPacing::kRealTime;
  options.rate = 10.0;  // 0.4 s of recording in 40 ms
  ReplaySource source(tmp.path() / "seq", options);
  const auto t0 = std::chrono::steady_clock::now();
  int n = 0;
  while (source.next()) ++n;
  EXPECT_EQ(n, 5);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(39));
}

TEST(ReplaySourceTest, StopEndsAPacedWait) {
  const test::TempDir tmp;
  write_sequence(tmp.path() / "seq", 3);
  ReplayOptions options;
  options.pacing = ReplayPacing::kRealTime;
  options.rate = 0.001;  // frame 1 would be due after 100 s
  ReplaySource source(tmp.path() / "seq", options);
  ASSERT_NE(source.next(), nullptr);  // frame 0 is due at once
  // Whether the stop lands before or during the wait, next() returns nullptr.
  std::thread stopper([&] { source.request_stop(); });
  EXPECT_EQ(source.next(), nullptr);
  stopper.join();
  EXPECT_EQ(source.next(), nullptr);
}

TEST(GeneratorSourceTest, EndsAtNullptrAndHonoursStop) {
  int calls = 0;
  GeneratorSource source(kCamera, [&]() -> std::unique_ptr<Frame> {
    ++calls;
    if (calls > 2) return nullptr;
    return std::make_unique<Frame>(make_frame(calls, calls));
  });
  EXPECT_NE(source.next(), nullptr);
  EXPECT_NE(source.next(), nullptr);
  EXPECT_EQ(source.next(), nullptr);
  EXPECT_EQ(source.next(), nullptr);
  EXPECT_EQ(calls, 3);  // not called again after the end

  GeneratorSource stopped(kCamera, [] { return std::make_unique<Frame>(); });
  stopped.request_stop();
  EXPECT_EQ(stopped.next(), nullptr);
}

}  // namespace
}  // namespace semex::pipeline
