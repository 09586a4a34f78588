// `semex run` and `semex experiment` end to end with the real binary, on a small camera so
// a mission of a few iterations takes seconds: every output is written and readable, the
// same seed flies the same trajectory, and the experiment aggregates real runs.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "semex/mapping/semantic_octree.hpp"
#include "support/cli_test.hpp"
#include "support/file_text.hpp"

namespace semex {
namespace {

namespace fs = std::filesystem;

// 128 x 72 at the same field of view: 16x cheaper to render than the default camera, and
// the oracle segmenter: these tests are about the mission, and the network would cost
// ~15 ms per frame (one test below flies with it).
const std::string kSmall =
    "--set camera.width=128 --set camera.height=72 --set segmentation.backend=oracle ";

std::string read(const fs::path& file) { return test::read_text(file); }

std::size_t lines_of(const std::string& text) {
  std::istringstream in(text);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += line.empty() ? 0 : 1;
  return n;
}

class RunCommand : public test::CliTest {};

TEST_F(RunCommand, DefaultMissionSegmentsWithTheNetwork) {
  const fs::path out = dir_ / "run";
  ASSERT_EQ(
      run("--set camera.width=128 --set camera.height=72 run --iterations 1 --out " + out.string()),
      0)
      << log();
  const nlohmann::json s = nlohmann::json::parse(read(out / "summary.json"));
  EXPECT_EQ(s["segmentation"], "onnx");
  EXPECT_GT(s["frames_fused"].get<int>(), 10);
}

TEST_F(RunCommand, FliesTheMissionAndWritesEveryOutput) {
  const fs::path out = dir_ / "run";
  ASSERT_EQ(run(kSmall + "run --iterations 4 --seed 3 --out " + out.string()), 0) << log();
  for (const char* name : {"metrics.csv", "trajectory.txt", "summary.json", "map.ot",
                           "map_color.ot", "map.ply", "map.png", "coverage.png", "entropy.png"}) {
    EXPECT_TRUE(fs::exists(out / name)) << name;
  }
  const std::string csv = read(out / "metrics.csv");
  EXPECT_EQ(csv.rfind("iteration,sim_time_s,path_length_m,entropy_total,", 0), 0u);
  EXPECT_NE(csv.find(",occupied_vessel,"), std::string::npos);
  EXPECT_NE(csv.find(",coverage_vessel,"), std::string::npos);
  EXPECT_NE(csv.find(",coverage_observable_total,"), std::string::npos);
  EXPECT_NE(csv.find(",coverage_observable_vessel,"), std::string::npos);
  EXPECT_NE(csv.find(",coverage_observable_floor,"), std::string::npos);
  EXPECT_EQ(lines_of(csv), 1u + 5u);  // header, the initial turn, 4 iterations
  const nlohmann::json s = nlohmann::json::parse(read(out / "summary.json"));
  for (const char* key :
       {"iterations", "termination", "coverage", "coverage_total", "occupied", "entropy_final",
        "path_length_m", "planning_ms_median", "mapping_ms_median", "seed", "gain"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["iterations"], 4);
  EXPECT_EQ(s["termination"], "iterations");
  EXPECT_EQ(s["seed"], 3);
  // Every frame's pose was checked against the scene, and none is inside it.
  EXPECT_EQ(s["collisions"]["poses_checked"].get<std::size_t>(),
            lines_of(read(out / "trajectory.txt")) - 2);  // less the two comment lines
  EXPECT_EQ(s["collisions"]["colliding_poses"], 0);
  EXPECT_TRUE(s["collisions"]["first"].is_null());
  EXPECT_EQ(s["gain"], "semantic_frontier");
  EXPECT_GT(s["path_length_m"].get<double>(), 1.0);
  EXPECT_GT(s["occupied"]["floor"].get<int>(), 0);
  // Coverage of the observable surface beside the raw one: per class (null for the sky,
  // which has no surface voxel) and in total, never below the raw figure.
  ASSERT_TRUE(s.contains("coverage_observable"));
  ASSERT_TRUE(s["coverage_observable"].is_object());
  EXPECT_TRUE(s["coverage_observable"]["sky"].is_null());
  ASSERT_TRUE(s["coverage_observable"]["vessel"].is_number());
  ASSERT_TRUE(s["coverage_observable_total"].is_number());
  EXPECT_GE(s["coverage_observable_total"].get<double>(), s["coverage_total"].get<double>());
  EXPECT_GE(s["coverage_observable"]["vessel"].get<double>(),
            s["coverage"]["vessel"].get<double>());
  // The 360-degree turn and four legs at 10 Hz: dozens of frames, one pose line each.
  const std::string traj = read(out / "trajectory.txt");
  EXPECT_GT(lines_of(traj), 2u + 60u);
  const auto tree = SemanticOcTree::load(out / "map.ot", 5);
  EXPECT_GT(tree->size(), 1000u);
  EXPECT_FALSE(cv::imread((out / "map.png").string()).empty());
  EXPECT_FALSE(cv::imread((out / "coverage.png").string()).empty());
}

TEST_F(RunCommand, SameSeedSameTrajectoryOtherSeedAnother) {
  const fs::path a = dir_ / "a", b = dir_ / "b", c = dir_ / "c";
  ASSERT_EQ(run(kSmall + "run --iterations 3 --seed 5 --out " + a.string()), 0) << log();
  ASSERT_EQ(run(kSmall + "run --iterations 3 --seed 5 --out " + b.string()), 0) << log();
  ASSERT_EQ(run(kSmall + "run --iterations 3 --seed 6 --out " + c.string()), 0) << log();
  EXPECT_EQ(read(a / "trajectory.txt"), read(b / "trajectory.txt"));
  EXPECT_NE(read(a / "trajectory.txt"), read(c / "trajectory.txt"));
}

TEST_F(RunCommand, GainAndWeightsComeFromTheConfig) {
  const fs::path out = dir_ / "prior";
  ASSERT_EQ(run(kSmall +
                "--set planner.gain=occupancy "
                "--set planner.class_weights=[0.2,0.2,0.2,0.2,0.2] run --iterations 1 "
                "--out " +
                out.string()),
            0)
      << log();
  const nlohmann::json s = nlohmann::json::parse(read(out / "summary.json"));
  EXPECT_EQ(s["gain"], "occupancy");
  EXPECT_EQ(s["class_weights"], nlohmann::json({0.2, 0.2, 0.2, 0.2, 0.2}));
}

TEST_F(RunCommand, BadGainOrWeightsAreConfigErrors) {
  EXPECT_EQ(run("--set planner.gain=curiosity run --iterations 1 --out " + dir_.string()), 2);
  EXPECT_NE(log().find("planner.gain"), std::string::npos) << log();
  EXPECT_EQ(run("--set planner.class_weights=[0.5,0.5] run --iterations 1 --out " + dir_.string()),
            2);
  EXPECT_NE(log().find("planner.class_weights"), std::string::npos) << log();
  EXPECT_EQ(run("run --iterations -3 --out " + dir_.string()), 2);
}

TEST_F(RunCommand, ExperimentRunsRealMissionsAndWritesThePapersTables) {
  const fs::path out = dir_ / "exp";
  ASSERT_EQ(run(kSmall + "experiment --out " + out.string() +
                " --seeds 0 --iterations 2 --methods bircher,frontier_vessel --jobs 2"),
            0)
      << log();
  EXPECT_TRUE(fs::exists(out / "runs" / "bircher" / "seed_0" / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "runs" / "frontier_vessel" / "seed_0" / "summary.json"));
  const std::string md = read(out / "experiment.md");
  EXPECT_NE(md.find("bircher"), std::string::npos) << md;
  EXPECT_NE(md.find("frontier_vessel"), std::string::npos) << md;
  EXPECT_NE(md.find("170.2"), std::string::npos) << md;  // the paper's figures beside ours
  EXPECT_TRUE(fs::exists(out / "coverage_vessel.png"));
}

TEST_F(RunCommand, PrintedJobsUnderGnuParallelMakeTheReportThatJobs2Makes) {
  ASSERT_EQ(std::system("command -v parallel > /dev/null 2>&1"), 0)
      << "GNU parallel is missing (tools/setup installs Debian's parallel)";
  const std::string sweep = " --seeds 0-1 --iterations 2 --methods bircher,occupancy";
  const fs::path pool = dir_ / "pool";
  const fs::path jobs = dir_ / "jobs";
  ASSERT_EQ(run(kSmall + "experiment --out " + pool.string() + sweep + " --jobs 2"), 0) << log();
  ASSERT_EQ(run(kSmall + "experiment --out " + jobs.string() + sweep +
                " --print-jobs | parallel --will-cite -j 2 --halt now,fail=1"),
            0)
      << log();
  ASSERT_EQ(run("experiment merge --out " + jobs.string()), 0) << log();
  // Everything but the timings (planning and mapping ms) is the flights' own.
  for (const char* file :
       {"coverage.csv", "gain.csv", "occupancy.csv", "target_coverage.csv", "curves.csv"}) {
    EXPECT_EQ(read(jobs / file), read(pool / file)) << file;
  }
  ASSERT_EQ(run(kSmall + "experiment --out " + jobs.string() + sweep + " --print-jobs"), 0);
  EXPECT_EQ(log(), "");  // nothing left to run
}

TEST_F(RunCommand, RunsThreadedByDefaultAndReportsBalancedAccounting) {
  const fs::path out = dir_ / "threaded";
  ASSERT_EQ(run(kSmall + "run --iterations 2 --seed 2 --checkpoint-s 0 --out " + out.string()), 0)
      << log();
  const nlohmann::json s = nlohmann::json::parse(read(out / "summary.json"));
  EXPECT_EQ(s["mode"], "threaded");
  ASSERT_TRUE(s.contains("pipeline")) << s.dump(2);
  EXPECT_TRUE(s["outputs_failed"].empty());
  const nlohmann::json& p = s["pipeline"];
  ASSERT_TRUE(p.is_object());
  EXPECT_EQ(p["termination"], "iterations");
  EXPECT_EQ(p["pacing"], "fast");
  const nlohmann::json& a = p["result"]["accounting"];
  EXPECT_EQ(a["balanced"], true) << a.dump(2);
  EXPECT_EQ(a["captured"].get<std::uint64_t>(), a["completed"].get<std::uint64_t>() +
                                                    a["dropped_total"].get<std::uint64_t>() +
                                                    a["rejected_total"].get<std::uint64_t>() +
                                                    a["in_flight_at_stop"].get<std::uint64_t>())
      << a.dump(2);
  EXPECT_GT(a["completed"].get<std::uint64_t>(), 10u);
  EXPECT_EQ(s["frames_fused"].get<std::uint64_t>(), a["completed"].get<std::uint64_t>());
  EXPECT_EQ(lines_of(read(out / "metrics.csv")), 1u + 3u);  // header, the turn, 2 iterations
  EXPECT_TRUE(fs::exists(out / "map.ot"));
}

TEST_F(RunCommand, SequentialModeWritesItsMode) {
  const fs::path out = dir_ / "sequential";
  ASSERT_EQ(run(kSmall + "run --mode sequential --iterations 1 --out " + out.string()), 0) << log();
  const nlohmann::json s = nlohmann::json::parse(read(out / "summary.json"));
  EXPECT_EQ(s["mode"], "sequential");
  EXPECT_FALSE(s.contains("pipeline"));
  EXPECT_EQ(lines_of(read(out / "metrics.csv")), 1u + 2u);
}

TEST_F(RunCommand, ThreadedFastPacingFliesTheSequentialTrajectory) {
  const fs::path t = dir_ / "t", q = dir_ / "q";
  ASSERT_EQ(
      run(kSmall + "run --mode threaded --pacing fast --iterations 2 --seed 4 --out " + t.string()),
      0)
      << log();
  ASSERT_EQ(run(kSmall + "run --mode sequential --iterations 2 --seed 4 --out " + q.string()), 0)
      << log();
  EXPECT_EQ(read(t / "trajectory.txt"), read(q / "trajectory.txt"));
}

TEST_F(RunCommand, AnOutputThatCannotBeWrittenCostsNeitherTheMapNorTheOthers) {
  for (const char* mode : {"threaded", "sequential"}) {
    SCOPED_TRACE(mode);
    const fs::path out = dir_ / mode;
    // A directory where metrics.csv should go: its rename fails.
    fs::create_directories(out / "metrics.csv" / "in_the_way");
    EXPECT_EQ(run(kSmall + "run --mode " + mode + " --iterations 1 --checkpoint-s 0 --out " +
                  out.string()),
              1)
        << log();
    EXPECT_NE(log().find("metrics.csv"), std::string::npos) << log();
    EXPECT_NO_THROW((void)SemanticOcTree::load(out / "map.ot", 5));
    for (const char* name : {"summary.json", "trajectory.txt", "map_color.ot", "map.ply", "map.png",
                             "coverage.png", "entropy.png"}) {
      EXPECT_TRUE(fs::exists(out / name)) << name;
    }
  }
}

TEST_F(RunCommand, AnUnwritableOutputDirectoryFailsBeforeTheFlight) {
  const fs::path file = dir_ / "a_file";
  std::ofstream(file) << "x";
  EXPECT_EQ(run(kSmall + "run --iterations 50 --out " + (file / "out").string()), 1) << log();
  EXPECT_NE(log().find((file / "out").string()), std::string::npos) << log();
  EXPECT_EQ(log().find("threaded pipeline"), std::string::npos) << "it flew first: " << log();
}

TEST_F(RunCommand, BadModeOrPacingIsAUsageErrorNamingTheOption) {
  EXPECT_EQ(run(kSmall + "run --mode bogus --iterations 1 --out " + dir_.string()), 2);
  EXPECT_NE(log().find("--mode"), std::string::npos) << log();
  EXPECT_NE(log().find("bogus"), std::string::npos) << log();
  EXPECT_EQ(run(kSmall + "run --pacing bogus --iterations 1 --out " + dir_.string()), 2);
  EXPECT_NE(log().find("--pacing"), std::string::npos) << log();
  EXPECT_NE(log().find("bogus"), std::string::npos) << log();
  EXPECT_EQ(run(kSmall + "run --checkpoint-s -1 --iterations 1 --out " + dir_.string()), 2);
  EXPECT_NE(log().find("--checkpoint-s"), std::string::npos) << log();
}

}  // namespace
}  // namespace semex
