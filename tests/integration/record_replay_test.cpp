// `semex record` end to end: the real binary flies waypoints and writes a TUM sequence; the
// reader gives back exactly the frames the simulator renders for that flight.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>

#include "pipeline/app_config.hpp"
#include "semex/io/depth_encoding.hpp"
#include "semex/io/tum_sequence_reader.hpp"
#include "semex/sim/depth_noise.hpp"
#include "semex/sim/renderer.hpp"
#include "semex/sim/vehicle.hpp"
#include "semex/sim/waypoint_file.hpp"
#include "support/cli_test.hpp"

namespace semex {
namespace {

namespace fs = std::filesystem;

class RecordReplay : public test::CliTest {};

TEST_F(RecordReplay, RecordedSequenceReadsBackAsTheRenderedFlight) {
  // A short flight: 1.5 m forward along the hull's south side, then a 30 degree turn.
  const fs::path waypoints = dir_ / "waypoints.txt";
  {
    std::ofstream out(waypoints);
    out << "# short test flight\n30 4 3 90\n30 5.5 3 90\n30 5.5 3 120\n";
  }
  const fs::path seq = dir_ / "seq";
  ASSERT_EQ(
      run("record --waypoints " + waypoints.string() + " --out " + seq.string() + " --seed 3"), 0)
      << log();

  const auto reader = TumSequenceReader::open(seq);
  const auto config = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml", {});
  const Renderer renderer(config.scene, config.camera, config.sky_class);
  const auto path = read_waypoint_file(waypoints);
  Vehicle vehicle(config.vehicle, path.front());
  vehicle.set_path({path.begin() + 1, path.end()});
  const Flight flight = vehicle.fly(config.camera.rate_hz, 120.0);
  ASSERT_TRUE(flight.done);
  ASSERT_EQ(reader.size(), flight.poses.size());
  EXPECT_EQ(reader.skipped_frames(), 0u);
  EXPECT_TRUE(reader.has_labels());
  EXPECT_EQ(reader.camera().width, config.camera.width);
  EXPECT_EQ(reader.camera().height, config.camera.height);

  for (std::size_t i = 0; i < reader.size(); ++i) {
    const auto frame = reader.read(i);
    Frame expected;
    renderer.render_frame(flight.poses[i].T_W_B, frame_noise_seed(3, i), expected);
    EXPECT_NEAR(frame->stamp, flight.poses[i].stamp, 1e-6);
    EXPECT_TRUE(frame->T_W_C.matrix().isApprox(expected.T_W_C.matrix(), 1e-9)) << "frame " << i;
    EXPECT_EQ(cv::norm(frame->bgr, expected.bgr, cv::NORM_INF), 0.0) << "frame " << i;
    EXPECT_EQ(cv::norm(frame->labels, expected.labels, cv::NORM_INF), 0.0) << "frame " << i;
    // Depth is stored at 1/5000 m: equal to the quantised render, exactly.
    const cv::Mat quantised = decode_depth(encode_depth(expected.depth));
    EXPECT_EQ(cv::norm(frame->depth, quantised, cv::NORM_INF), 0.0) << "frame " << i;
    EXPECT_GT(cv::countNonZero(frame->depth), frame->depth.total() / 10) << "frame " << i;
  }
}

TEST_F(RecordReplay, RefusesToOverwriteASequenceUnlessAsked) {
  const fs::path waypoints = dir_ / "w.txt";
  {
    std::ofstream out(waypoints);
    out << "30 4 3 90\n30 4.2 3 90\n";
  }
  const fs::path seq = dir_ / "seq";
  ASSERT_EQ(run("record --waypoints " + waypoints.string() + " --out " + seq.string()), 0) << log();
  EXPECT_EQ(run("record --waypoints " + waypoints.string() + " --out " + seq.string()), 1);
  EXPECT_EQ(
      run("record --waypoints " + waypoints.string() + " --out " + seq.string() + " --overwrite"),
      0)
      << log();
}

TEST_F(RecordReplay, BadWaypointFileIsAnErrorNamingFileAndLine) {
  const fs::path waypoints = dir_ / "bad.txt";
  {
    std::ofstream out(waypoints);
    out << "30 4 3 90\n30 four 3 90\n";
  }
  EXPECT_EQ(run("record --waypoints " + waypoints.string() + " --out " + (dir_ / "s").string()), 1);
  EXPECT_NE(log().find("bad.txt:2"), std::string::npos) << log();
}

}  // namespace
}  // namespace semex
