// `semex map` end to end: the real binary flies a short path, fuses it and writes a map that
// loads back with the configured classes, the exports, the pictures and the report; a
// recorded sequence replayed on the staged pipeline's threads builds the same map as the
// sequential run, replays no faster than its stamps allow when paced, accounts for every
// frame and stops cleanly on SIGINT; bad arguments fail with a message naming what is wrong.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "semex/io/tum_sequence_reader.hpp"
#include "semex/mapping/semantic_octree.hpp"
#include "support/cli_test.hpp"
#include "support/spawned_cli.hpp"

namespace semex {
namespace {

namespace fs = std::filesystem;

class MapCommand : public test::CliTest {
 protected:
  fs::path waypoints() const {
    const fs::path file = dir_ / "waypoints.txt";
    std::ofstream out(file);
    out << "# 3 m along the hull's south side\n30 4 3 90\n33 4 3 90\n";
    return file;
  }

  // Records a short flight (1.5 m along the hull, then a 30 degree turn; about 2.5 s at
  // 10 Hz) with a small camera, so that mapping it takes little time. Labels included.
  fs::path record_sequence() {
    const fs::path file = dir_ / "sequence_waypoints.txt";
    {
      std::ofstream out(file);
      out << "30 4 3 90\n30 5.5 3 90\n30 5.5 3 120\n";
    }
    const fs::path seq = dir_ / "seq";
    EXPECT_EQ(run("--set camera.width=128 --set camera.height=72 record --waypoints " +
                  file.string() + " --out " + seq.string()),
              0)
        << log();
    return seq;
  }

  // `semex map` of a sequence with the oracle (the sequence's labels), no ground truth.
  int map_sequence(const fs::path& seq, const fs::path& out, const std::string& extra = "") {
    return run("--set segmentation.backend=oracle map --no-ground-truth --sequence " +
               seq.string() + " --out " + out.string() + " " + extra);
  }

  static nlohmann::json report_of(const fs::path& out) {
    std::ifstream in(out / "map_report.json");
    return nlohmann::json::parse(in);
  }

  static std::string bytes_of(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
};

// The frame accounting of a run that was not stopped: the pipeline's identity holds, and the
// top-level keys add up to every frame of the source.
void expect_every_frame_accounted(const nlohmann::json& report) {
  const auto& acc = report["pipeline"]["accounting"];
  EXPECT_TRUE(acc["balanced"].get<bool>()) << acc["check"];
  EXPECT_EQ(acc["captured"], report["frames"]);
  EXPECT_EQ(acc["completed"], report["fused"]);
  EXPECT_EQ(acc["in_flight_at_stop"].get<std::uint64_t>(), 0u);
  std::uint64_t rejected = 0;
  for (const auto& [reason, n] : report["rejected"].items()) rejected += n.get<std::uint64_t>();
  EXPECT_EQ(report["fused"].get<std::uint64_t>() + rejected +
                report["unreadable"].get<std::uint64_t>() + report["dropped"].get<std::uint64_t>(),
            report["frames"].get<std::uint64_t>())
      << report.dump(2);
}

TEST_F(MapCommand, FusesAFlightAndWritesMapExportsPicturesAndReport) {
  const fs::path out = dir_ / "map";
  ASSERT_EQ(run("--set segmentation.backend=oracle map --waypoints " + waypoints().string() +
                " --out " + out.string()),
            0)
      << log();
  for (const char* name : {"map.ot", "map_color.ot", "map.ply", "map_perspective.png",
                           "map_top.png", "map_report.json"}) {
    EXPECT_TRUE(fs::exists(out / name)) << name;
  }
  const auto tree = SemanticOcTree::load(out / "map.ot", 5);
  EXPECT_GT(tree->size(), 1000u);
  EXPECT_FALSE(cv::imread((out / "map_top.png").string()).empty());
  std::ifstream in(out / "map_report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_GT(report["fused"].get<int>(), 10);
  EXPECT_EQ(report["fused"], report["frames"]);
  const auto& m = report["metrics"];
  EXPECT_GT(m["occupied"].get<double>(), 100.0);
  // The flight looks at the hull: vessel voxels are mapped and classified correctly.
  EXPECT_GT(m["coverage_per_class"][2].get<double>(), 0.0);
  EXPECT_GT(m["class_accuracy_per_class"][2].get<double>(), 0.95);
  EXPECT_EQ(report["segmentation"]["backend"], "oracle");
  EXPECT_DOUBLE_EQ(report["segmentation"]["pixel_accuracy"].get<double>(), 1.0);
  // Each frame's class of the mapped surface voxels, beside the fused one on the same voxels.
  const auto& f = report["fusion_versus_frames"];
  EXPECT_GT(f["voxels"].get<std::uint64_t>(), 100u);
  EXPECT_LE(f["voxels"].get<std::uint64_t>(), m["covered"].get<std::uint64_t>());
  EXPECT_GE(f["frame_votes"].get<std::uint64_t>(), f["voxels"].get<std::uint64_t>());
  EXPECT_GT(f["single_frame_accuracy"].get<double>(), 0.9);
  EXPECT_GT(f["fused_accuracy"].get<double>(), 0.9);
  EXPECT_EQ(report["mode"], "threaded");
  EXPECT_FALSE(report["stopped"].get<bool>());
  expect_every_frame_accounted(report);
}

// coverage.csv: a row per waypoint (the start first) at the path length flown to it, measured
// once its frame is fused, so coverage only grows along the rows and the last row is the
// report's; uncovered_observable.csv lists the observable voxels the report counts as missed.
TEST_F(MapCommand, AFlightWritesItsCoverageAtEachWaypointAndTheVoxelsItMissed) {
  const fs::path file = dir_ / "turn.txt";
  {
    std::ofstream f(file);
    f << "30 4 3 90\n33 4 3 90\n33 4 3 45  # a turn on the spot\n";
  }
  const fs::path out = dir_ / "map";
  ASSERT_EQ(run("--set segmentation.backend=oracle map --mode sequential --waypoints " +
                file.string() + " --out " + out.string()),
            0)
      << log();
  const nlohmann::json report = report_of(out);
  std::ifstream in(out / "coverage.csv");
  std::string header;
  ASSERT_TRUE(std::getline(in, header));
  EXPECT_EQ(header.rfind("waypoint,path_length_m,sim_time_s,frames,coverage_observable_total,"
                         "coverage_observable_sky,",
                         0),
            0u)
      << header;
  EXPECT_NE(header.find(",coverage_total,"), std::string::npos) << header;
  EXPECT_NE(header.find(",coverage_vessel"), std::string::npos) << header;
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string field; std::getline(ss, field, ',');) fields.push_back(field);
    rows.push_back(fields);
  }
  ASSERT_EQ(rows.size(), 3u);
  const double length[] = {0.0, 3.0, 3.0};
  double last_coverage = -1.0;
  double last_time = -1.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 4u + 2u * 6u) << i;
    EXPECT_EQ(rows[i][0], std::to_string(i + 1));
    EXPECT_NEAR(std::stod(rows[i][1]), length[i], 1e-6) << i;
    const double t = std::stod(rows[i][2]);
    EXPECT_GT(t, last_time) << i;
    last_time = t;
    const double c = std::stod(rows[i][4]);
    EXPECT_GE(c, last_coverage) << i;
    last_coverage = c;
  }
  EXPECT_EQ(rows[0][3], "1");  // the start's frame alone
  EXPECT_EQ(std::stoul(rows.back()[3]), report["fused"].get<std::uint64_t>());
  const auto& m = report["metrics"];
  EXPECT_GT(last_coverage, 0.0);
  EXPECT_NEAR(last_coverage, m["coverage_observable_total"].get<double>(), 1e-12);
  // The vessel's raw coverage (class 2) in the last column group, as in the report.
  EXPECT_NEAR(std::stod(rows.back()[4 + 6 + 1 + 2]), m["coverage_per_class"][2].get<double>(),
              1e-12);

  std::ifstream un(out / "uncovered_observable.csv");
  std::string line;
  ASSERT_TRUE(std::getline(un, line));
  EXPECT_EQ(line, "x,y,z,class");
  std::uint64_t uncovered = 0;
  while (std::getline(un, line)) ++uncovered;
  EXPECT_EQ(uncovered, m["observable_voxels"].get<std::uint64_t>() -
                           m["covered_observable"].get<std::uint64_t>());
}

// The oracle wrong on 30 % of its tiles, drawn anew each frame: one frame's classes of the
// mapped voxels are as wrong, the fused map's much less (the errors do not repeat, the truth
// does), and on the same voxels.
TEST_F(MapCommand, FusionCorrectsMistakesThatDoNotRepeatFromFrameToFrame) {
  const fs::path out = dir_ / "map";
  ASSERT_EQ(run("--set segmentation.backend=oracle --set segmentation.oracle.confusion=0.3 map "
                "--waypoints " +
                waypoints().string() + " --out " + out.string()),
            0)
      << log();
  const nlohmann::json report = report_of(out);
  EXPECT_LT(report["segmentation"]["pixel_accuracy"].get<double>(), 0.85);
  const auto& f = report["fusion_versus_frames"];
  ASSERT_GT(f["voxels"].get<std::uint64_t>(), 100u) << f.dump();
  const double single = f["single_frame_accuracy"].get<double>();
  const double fused = f["fused_accuracy"].get<double>();
  EXPECT_LT(single, 0.85) << f.dump();
  EXPECT_GT(fused, single + 0.05) << f.dump();
  EXPECT_GT(f["majority_vote_accuracy"].get<double>(), single) << f.dump();
}

TEST_F(MapCommand, ThreadedAndSequentialReplaysOfASequenceBuildTheSameMap) {
  const fs::path seq = record_sequence();
  const std::size_t frames = TumSequenceReader::open(seq).size();
  ASSERT_GT(frames, 10u);
  // Threaded is the default; `block` on every edge is the default configuration.
  const fs::path threaded = dir_ / "threaded";
  const fs::path sequential = dir_ / "sequential";
  ASSERT_EQ(map_sequence(seq, threaded), 0) << log();
  ASSERT_EQ(map_sequence(seq, sequential, "--mode sequential"), 0) << log();

  const nlohmann::json a = report_of(threaded);
  const nlohmann::json b = report_of(sequential);
  EXPECT_EQ(a["mode"], "threaded");
  EXPECT_EQ(a["pipeline"]["mode"], "threaded");
  EXPECT_EQ(b["mode"], "sequential");
  EXPECT_EQ(b["pipeline"]["mode"], "sequential");
  for (const nlohmann::json* r : {&a, &b}) {
    EXPECT_EQ((*r)["frames"].get<std::size_t>(), frames);
    EXPECT_EQ((*r)["fused"].get<std::size_t>(), frames);
    EXPECT_FALSE((*r)["stopped"].get<bool>());
    // The scoring decorator saw every frame in both modes: the oracle is exact.
    EXPECT_DOUBLE_EQ((*r)["segmentation"]["pixel_accuracy"].get<double>(), 1.0);
    expect_every_frame_accounted(*r);
  }
  EXPECT_EQ(a["fused"], b["fused"]);
  EXPECT_EQ(a["nodes"], b["nodes"]);
  const std::string map_a = bytes_of(threaded / "map.ot");
  EXPECT_GT(map_a.size(), 1000u);
  EXPECT_TRUE(map_a == bytes_of(sequential / "map.ot")) << "map.ot differs between the modes";
}

TEST_F(MapCommand, StampsPacingReplaysNoFasterThanTheStampsAtTheRate) {
  const fs::path seq = record_sequence();
  const auto reader = TumSequenceReader::open(seq);
  ASSERT_GT(reader.size(), 10u);
  const double duration_s = reader.stamp(reader.size() - 1) - reader.stamp(0);
  ASSERT_GT(duration_s, 1.0);
  constexpr double kRate = 4.0;
  const fs::path out = dir_ / "paced";
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(map_sequence(seq, out, "--pacing stamps --rate 4"), 0) << log();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // A lower bound only: the last frame is not released before its stamp; a slow machine may
  // take any longer.
  constexpr double kSlack_s = 0.02;
  EXPECT_GE(wall_s, duration_s / kRate - kSlack_s);
  const nlohmann::json report = report_of(out);
  EXPECT_GE(report["pipeline"]["wall_ms"].get<double>(), 1000.0 * (duration_s / kRate - kSlack_s));
  EXPECT_EQ(report["fused"].get<std::size_t>(), reader.size());
  expect_every_frame_accounted(report);
}

TEST_F(MapCommand, BadPipelineOptionsAreUsageErrorsNamingTheOption) {
  // Checked before the sequence is opened: no recording needed.
  const std::string seq = (dir_ / "any_sequence").string();
  const std::string out = (dir_ / "m").string();
  const auto expect_usage_error = [&](const std::string& args, const std::string& option) {
    EXPECT_EQ(run("map --out " + out + " " + args), 2) << args << "\n" << log();
    EXPECT_NE(log().find(option), std::string::npos) << args << "\n" << log();
  };
  expect_usage_error("--sequence " + seq + " --pacing bogus", "--pacing");
  expect_usage_error("--sequence " + seq + " --pacing stamps --rate 0", "--rate");
  expect_usage_error("--sequence " + seq + " --pacing stamps --rate -1", "--rate");
  expect_usage_error("--sequence " + seq + " --rate 2", "--rate");  // needs --pacing stamps
  expect_usage_error("--sequence " + seq + " --mode x", "--mode");
  const std::string wp = waypoints().string();
  expect_usage_error("--waypoints " + wp + " --pacing stamps", "--pacing");
  expect_usage_error("--waypoints " + wp + " --pacing fast", "--pacing");
}

TEST_F(MapCommand, SigintStopsTheReplayAndWritesTheMapFusedSoFar) {
  const fs::path seq = record_sequence();
  const fs::path out = dir_ / "stopped";
  // At 1/20 of real time the replay would take about a minute: only the signal ends it soon.
  const std::vector<std::string> args = {SEMEX_CLI_PATH,
                                         "--set",
                                         "segmentation.backend=oracle",
                                         "map",
                                         "--no-ground-truth",
                                         "--sequence",
                                         seq.string(),
                                         "--out",
                                         out.string(),
                                         "--pacing",
                                         "stamps",
                                         "--rate",
                                         "0.05"};
  // Its output comes through a pipe: the test reads it (blocking) up to the "fusing" line,
  // which is logged once the signal handler is installed and the pipeline built, so a SIGINT
  // from then on is a clean stop (before or during the run alike). No timed wait.
  test::SpawnedCli cli(args);
  ASSERT_TRUE(cli.started());
  const bool ready = cli.wait_for_output("fusing");
  if (ready) {
    EXPECT_TRUE(cli.signal(SIGINT));
  }
  const int status = cli.wait();
  const std::string& output = cli.output();
  ASSERT_TRUE(ready) << output;
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 0) << output;

  const nlohmann::json report = report_of(out);
  EXPECT_TRUE(report["stopped"].get<bool>());
  EXPECT_TRUE(report["pipeline"]["stopped"].get<bool>());
  EXPECT_TRUE(report["pipeline"]["accounting"]["balanced"].get<bool>());
  EXPECT_LT(report["fused"].get<std::size_t>(), report["frames"].get<std::size_t>());
  // What was fused is on disk and loads (an empty map is a valid map too).
  EXPECT_NO_THROW((void)SemanticOcTree::load(out / "map.ot", 5));
  EXPECT_TRUE(fs::exists(out / "map_report.json"));
}

TEST_F(MapCommand, FusesWithTheNetworkAndScoresItsPixelsAgainstTheLabels) {
  const fs::path out = dir_ / "map";
  ASSERT_EQ(run("--set camera.width=128 --set camera.height=72 map --waypoints " +
                waypoints().string() + " --out " + out.string()),
            0)
      << log();
  std::ifstream in(out / "map_report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["segmentation"]["backend"], "onnx");
  // Along the hull's south side the network labels 99.8 % of the pixels right and every
  // scored voxel (about 400) ends up with its true class; 0.9 leaves room for another
  // machine's floating point, not for a network or a fusion that is wrong.
  EXPECT_GT(report["segmentation"]["pixel_accuracy"].get<double>(), 0.9);
  EXPECT_LE(report["segmentation"]["pixel_accuracy"].get<double>(), 1.0);
  EXPECT_GT(report["fused"].get<int>(), 10);
  const auto& f = report["fusion_versus_frames"];
  EXPECT_GT(f["voxels"].get<std::uint64_t>(), 100u);
  for (const char* key : {"single_frame_accuracy", "majority_vote_accuracy", "fused_accuracy"}) {
    EXPECT_GT(f[key].get<double>(), 0.9) << key;
    EXPECT_LE(f[key].get<double>(), 1.0) << key;
  }
  // --confidence belongs to the oracle.
  EXPECT_EQ(
      run("map --confidence 0.9 --waypoints " + waypoints().string() + " --out " + out.string()),
      2);
}

// `semex profile --sequence`: the open loop on a recording, paced by its stamps, reported in
// the closed loop's profile.json schema: every stage and the capture -> map latency of every
// frame, no planning stage.
TEST_F(MapCommand, ProfileOfARecordedSequenceReportsStageAndEndToEndLatencies) {
  const fs::path seq = record_sequence();
  const fs::path out = dir_ / "profile";
  ASSERT_EQ(run("--set segmentation.backend=oracle profile --sequence " + seq.string() +
                " --rate 4 --out " + out.string()),
            0)
      << log();
  for (const char* name : {"profile.json", "profile.md", "trace.json", "map.ot"}) {
    EXPECT_TRUE(fs::exists(out / name)) << name;
  }
  std::ifstream in(out / "profile.json");
  const nlohmann::json p = nlohmann::json::parse(in);
  const std::uint64_t frames = p["sequence"]["frames"].get<std::uint64_t>();
  EXPECT_GT(frames, 10u);
  EXPECT_EQ(p["frames"]["captured"].get<std::uint64_t>(), frames);
  EXPECT_EQ(p["frames"]["completed"].get<std::uint64_t>(), frames);
  EXPECT_TRUE(p["frames"]["accounting_holds"].get<bool>());
  EXPECT_DOUBLE_EQ(p["sequence"]["replay_rate"].get<double>(), 4.0);
  for (const char* stage : {"capture", "segmentation", "projection", "fusion"}) {
    EXPECT_EQ(p["stages"][stage]["count"].get<std::uint64_t>(), frames) << stage;
  }
  EXPECT_EQ(p["stages"]["planning"]["count"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(p["end_to_end"]["capture_to_map"]["count"].get<std::uint64_t>(), frames);
  EXPECT_GT(p["end_to_end"]["capture_to_map"]["p99_ms"].get<double>(), 0.0);
  EXPECT_EQ(p["pipeline"]["pacing"], "recorded_stamps");
}

TEST_F(MapCommand, NeedsExactlyOneSource) {
  EXPECT_EQ(run("map --out " + (dir_ / "m").string()), 2) << log();
  EXPECT_NE(log().find("exactly one of --sequence"), std::string::npos) << log();
  EXPECT_EQ(run("map --sequence x --waypoints y --out " + (dir_ / "m").string()), 2) << log();
}

// The lines of an index file (rgb.txt, depth.txt) with its data lines i in [first, last)
// left out; comments stay.
void drop_index_lines(const fs::path& file, std::size_t first, std::size_t last) {
  std::ifstream in(file);
  std::string text, line;
  std::size_t data = 0;
  while (std::getline(in, line)) {
    const bool comment = line.empty() || line[0] == '#';
    if (comment || data < first || data >= last) text += line + "\n";
    if (!comment) ++data;
  }
  in.close();
  std::ofstream(file) << text;
}

TEST_F(MapCommand, FramesASequenceLosesAreSaidAndReportedAndNoneLeftIsAnError) {
  const fs::path seq = record_sequence();
  const std::size_t entries = TumSequenceReader::open(seq).size();
  ASSERT_GT(entries, 10u);
  drop_index_lines(seq / "depth.txt", 4, 7);  // three rgb frames lose their depth image
  const fs::path out = dir_ / "holes";
  ASSERT_EQ(map_sequence(seq, out), 0) << log();
  EXPECT_NE(log().find("3 of the " + std::to_string(entries) +
                       " entries of rgb.txt are not replayed: 3 without a depth image"),
            std::string::npos)
      << log();
  const nlohmann::json report = report_of(out);
  EXPECT_EQ(report["sequence"]["rgb_entries"], entries);
  EXPECT_EQ(report["sequence"]["frames"], entries - 3);
  EXPECT_EQ(report["sequence"]["skipped_no_depth"], 3u);
  EXPECT_EQ(report["frames"], entries - 3);

  drop_index_lines(seq / "depth.txt", 0, entries);
  EXPECT_EQ(map_sequence(seq, dir_ / "none"), 1) << log();
  EXPECT_NE(log().find("no frame to replay: none of the " + std::to_string(entries) +
                       " entries of rgb.txt has a depth image"),
            std::string::npos)
      << log();
}

TEST_F(MapCommand, AWaypointFarOffIsAnErrorNamingTheFileBeforeAnythingIsFlown) {
  // 1e7 m ran out of memory building the flight; 1e300 overflowed the time bound to inf.
  for (const std::string far : {"1e7", "1e300"}) {
    const fs::path file = dir_ / ("far_" + far + ".txt");
    std::ofstream(file) << "10 4 3 60\n" << far << " 4 3 60\n";
    EXPECT_EQ(run("--set segmentation.backend=oracle map --waypoints " + file.string() + " --out " +
                  (dir_ / "far").string()),
              1)
        << log();
    EXPECT_NE(log().find(file.string() + ": flying these waypoints may take up to"),
              std::string::npos)
        << log();
    EXPECT_NE(log().find("more than the 14400 s a flight may last (waypoint 2 lies outside"),
              std::string::npos)
        << log();
  }
}

TEST_F(MapCommand, MissingSequenceIsAnErrorNamingIt) {
  const fs::path missing = dir_ / "no_such_sequence";
  EXPECT_EQ(run("map --sequence " + missing.string() + " --out " + (dir_ / "m").string()), 1);
  EXPECT_NE(log().find("no_such_sequence"), std::string::npos) << log();
}

}  // namespace
}  // namespace semex
