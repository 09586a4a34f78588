// `semex experiment`: seed specs, the methods' assignments, the child's arguments, and the
// whole command against a stand-in for `semex run` (a shell script that writes metrics.csv
// and summary.json from its arguments): runs, resume, failures, a configuration error that
// stops the method's other seeds, stop requests; and the real CLI for options and `merge`.

#include "pipeline/app/experiment_command.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "pipeline/app/experiment_report.hpp"
#include "pipeline/app/global_options.hpp"
#include "support/cli_test.hpp"
#include "support/file_text.hpp"
#include "support/temp_dir.hpp"
#include "unit/app/run_dir_fixture.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// -- seeds, methods, arguments ----------------------------------------------------------------

TEST(SeedSpec, AcceptsRangesListsAndMixes) {
  EXPECT_EQ(parse_seed_spec("0-9"), (std::vector<std::uint64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(parse_seed_spec("7"), (std::vector<std::uint64_t>{7}));
  EXPECT_EQ(parse_seed_spec("1,3,5"), (std::vector<std::uint64_t>{1, 3, 5}));
  EXPECT_EQ(parse_seed_spec("10-12, 0 ,4-4"), (std::vector<std::uint64_t>{10, 11, 12, 0, 4}));
}

TEST(SeedSpec, RejectsMalformedBackwardsRepeatedAndHugeSpecs) {
  for (const char* bad : {"", "a", "1,,2", "-3", "1-", "-", "5-3", "1.5", "+2", "2,2", "0-3,3",
                          "0-99999999999", "1-2-3"}) {
    EXPECT_THROW((void)parse_seed_spec(bad), UsageError) << "'" << bad << "'";
  }
  try {
    (void)parse_seed_spec("0-4,x");
    FAIL() << "no exception";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos) << e.what();
  }
}

TEST(ExperimentMethods, AreThePapersGainsAtBothClampingsAndOurs) {
  const std::vector<ExperimentMethod> m = experiment_methods();
  std::vector<std::string> names;
  for (const ExperimentMethod& e : m) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"bircher", "occupancy", "occupancy_c01",
                                             "semantic_uniform", "semantic_vessel",
                                             "semantic_uniform_c01", "semantic_vessel_c01",
                                             "frontier_uniform", "frontier_vessel"}));
  EXPECT_EQ(m[0].assignments, (std::vector<std::string>{"planner.gain=bircher"}));
  EXPECT_EQ(m[1].assignments, (std::vector<std::string>{"planner.gain=occupancy"}));
  EXPECT_EQ(m[2].assignments,
            (std::vector<std::string>{"planner.gain=occupancy", "mapping.clamp_min=0.01",
                                      "mapping.clamp_max=0.99"}));
  EXPECT_EQ(m[3].assignments,
            (std::vector<std::string>{"planner.gain=semantic",
                                      "planner.class_weights=[0.2,0.2,0.2,0.2,0.2]"}));
  EXPECT_EQ(m[4].assignments,
            (std::vector<std::string>{"planner.gain=semantic",
                                      "planner.class_weights=[0.1,0.1,0.6,0.1,0.1]"}));
  EXPECT_EQ(m[6].assignments,
            (std::vector<std::string>{"planner.gain=semantic",
                                      "planner.class_weights=[0.1,0.1,0.6,0.1,0.1]",
                                      "mapping.clamp_min=0.01", "mapping.clamp_max=0.99"}));
  EXPECT_EQ(m[7].assignments,
            (std::vector<std::string>{"planner.gain=semantic_frontier",
                                      "planner.class_weights=[0.2,0.2,0.2,0.2,0.2]"}));
  EXPECT_EQ(m[8].assignments,
            (std::vector<std::string>{"planner.gain=semantic_frontier",
                                      "planner.class_weights=[0.1,0.1,0.6,0.1,0.1]"}));
}

TEST(ExperimentMethods, SelectionKeepsTheGivenOrderAndRejectsUnknownNames) {
  const auto chosen = select_methods("frontier_vessel, bircher");
  ASSERT_EQ(chosen.size(), 2u);
  EXPECT_EQ(chosen[0].name, "frontier_vessel");
  EXPECT_EQ(chosen[1].name, "bircher");
  try {
    (void)select_methods("bircher,frontier");
    FAIL() << "no exception";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("'frontier'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("semantic_vessel"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)select_methods(""), UsageError);
  EXPECT_THROW((void)select_methods("bircher,bircher"), UsageError);
}

TEST(ExperimentArguments, GlobalOptionsThenTheMethodsThenTheRun) {
  GlobalOptions global;
  global.config_file = "cfg/exp.yaml";
  global.assignments = {"camera.hfov_deg=80", "planner.lambda=0.3"};
  const ExperimentMethod method = experiment_methods()[4];
  EXPECT_EQ(
      run_arguments(global, method, 7, 2000, "out/runs/semantic_vessel/seed_7"),
      (std::vector<std::string>{"--config", "cfg/exp.yaml", "--set", "camera.hfov_deg=80", "--set",
                                "planner.lambda=0.3", "--set", "planner.gain=semantic", "--set",
                                "planner.class_weights=[0.1,0.1,0.6,0.1,0.1]", "run", "--mode",
                                "sequential", "--seed", "7", "--iterations", "2000", "--out",
                                "out/runs/semantic_vessel/seed_7"}));
}

// -- the command against a stand-in for `semex run` -------------------------------------------

class ExperimentCommandTest : public ::testing::Test {
 protected:
  ExperimentCommandTest() {
    // The stand-in: the arguments into args.txt, then occupancy fails, bircher is a
    // configuration error (exit 2), anything else writes a complete run of T iterations with
    // coverage_vessel = coverage_observable_vessel = coverage_observable_total = i / T, path
    // length i m and sim time 2 i s at iteration i.
    const std::string script = std::string(R"SH(#!/bin/sh
out=; seed=; iterations=; prev=
for a in "$@"; do
  case "$prev" in
    --out) out=$a ;;
    --seed) seed=$a ;;
    --iterations) iterations=$a ;;
  esac
  prev=$a
done
printf '%s\n' "$@" > "$out/args.txt"
case "$*" in
  *planner.gain=occupancy*) echo "occupancy planner exploded" >&2; exit 1 ;;
  *planner.gain=bircher*) echo "configuration error: planner.gain" >&2; exit 2 ;;
esac
awk -v T="$iterations" -v S="$seed" 'BEGIN {
  print ")SH") + test::kMetricsHeader +
                               R"SH(,coverage_observable_vessel,coverage_observable_total"
  for (i = 0; i <= T; i++)
    printf "%d,%d,%d,%d,1,1,%d,1,1,%d,0,1,%d,%.3f,0,0.1,%.3f,%d,%d,4,%.3f,%.3f\n", i, 2 * i, i, 100 - i, i, 10 * i, i, i / T, i / T, (i > 0) * (100 + S), 150 + S, i / T, i / T
}' > "$out/metrics.csv"
printf '{"iterations": %s, "termination": "iterations", "coverage": {"sky": 0, "floor": 0.1, "vessel": 1}, "coverage_total": 1, "occupied": {"sky": 0, "floor": 1, "vessel": 3}, "entropy_final": 1, "path_length_m": 3, "planning_ms_median": 100, "mapping_ms_median": 150, "seed": %s, "gain": "g", "class_weights": []}\n' "$iterations" "$seed" > "$out/summary.json"
echo "run finished"
)SH";
    program_ = temp_.write("fake_semex", script);
    fs::permissions(program_, fs::perms::owner_all);
    global_.config_file = "my.yaml";
    global_.assignments = {"camera.hfov_deg=80"};
    options_.out = out_;
    options_.iterations = 3;
    options_.program = program_;
  }

  [[nodiscard]] ExperimentOutcome run(const std::function<bool()>& stop = [] { return false; }) {
    return run_experiment(global_, options_, stop);
  }

  test::TempDir temp_;
  const fs::path out_ = temp_.path() / "exp";
  fs::path program_;
  GlobalOptions global_;
  ExperimentOptions options_;
};

TEST_F(ExperimentCommandTest, RunsEachSeedAsAChildAndWritesTheReport) {
  options_.methods = "semantic_vessel";
  options_.seeds = "0-1";
  options_.jobs = 2;
  const ExperimentOutcome outcome = run();
  EXPECT_EQ(outcome.planned, 2u);
  EXPECT_EQ(outcome.completed, 2u);
  EXPECT_EQ(outcome.failed, 0u);
  EXPECT_FALSE(outcome.stopped);
  EXPECT_FALSE(outcome.report_has_failures);

  const fs::path run1 = out_ / "runs/semantic_vessel/seed_1";
  EXPECT_EQ(
      lines_of(run1 / "args.txt"),
      (std::vector<std::string>{
          "--config", "my.yaml", "--set", "camera.hfov_deg=80", "--set", "planner.gain=semantic",
          "--set", "planner.class_weights=[0.1,0.1,0.6,0.1,0.1]", "run", "--mode", "sequential",
          "--seed", "1", "--iterations", "3", "--out", run1.string()}));
  EXPECT_EQ(test::read_text(run1 / "log.txt"), "run finished\n");

  const std::string md = test::read_text(out_ / "experiment.md");
  // planning (it >= 1) is 100 + seed: 100 and 101 -> 100.5; mapping 150 + seed -> 150.5.
  EXPECT_NE(md.find("| semantic_vessel | 2 | 100.5 ± 0.7 | 150.5 ± 0.7 |"), std::string::npos)
      << md;
  // The observable coverage i / 3 reaches both targets at the last iteration, 3: 3 m, 6 s.
  EXPECT_NE(md.find("| semantic_vessel | 2 | 2 / 2 | 3 | 3.0 | 6.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("iteration cap (3)"), std::string::npos) << md;
  EXPECT_TRUE(fs::is_regular_file(out_ / "coverage_vessel.png"));
}

TEST_F(ExperimentCommandTest, ResumingSkipsCompleteRunsAndRedoesStoppedOnes) {
  options_.methods = "semantic_uniform";
  options_.seeds = "0-2";
  test::write_run(temp_, "exp", "semantic_uniform", 0, test::metrics_csv({{}}),
                  test::summary_json(0.5, 0.5));
  test::write_run(temp_, "exp", "semantic_uniform", 1, test::metrics_csv({{}}),
                  test::summary_json(0.5, 0.5, "stopped"));
  const ExperimentOutcome outcome = run();
  EXPECT_EQ(outcome.skipped, 1u);
  EXPECT_EQ(outcome.completed, 2u);
  EXPECT_FALSE(fs::exists(out_ / "runs/semantic_uniform/seed_0/args.txt"));  // not rerun
  EXPECT_TRUE(fs::exists(out_ / "runs/semantic_uniform/seed_1/args.txt"));   // redone

  fs::remove(out_ / "runs/semantic_uniform/seed_2/args.txt");
  const ExperimentOutcome again = run();
  EXPECT_EQ(again.skipped, 3u);
  EXPECT_EQ(again.completed, 0u);
  EXPECT_FALSE(fs::exists(out_ / "runs/semantic_uniform/seed_2/args.txt"));
}

TEST_F(ExperimentCommandTest, FailuresAreReportedAndTheOtherRunsGoOn) {
  options_.methods = "occupancy,semantic_uniform,bircher";
  options_.seeds = "0-1";
  const ExperimentOutcome outcome = run();
  EXPECT_EQ(outcome.planned, 6u);
  EXPECT_EQ(outcome.completed, 2u);  // semantic_uniform
  EXPECT_EQ(outcome.failed, 3u);     // occupancy x2, bircher seed 0
  EXPECT_EQ(outcome.not_run, 1u);    // bircher seed 1: same configuration error
  EXPECT_TRUE(outcome.report_has_failures);
  EXPECT_FALSE(fs::exists(out_ / "runs/bircher/seed_1"));
  EXPECT_NE(test::read_text(out_ / "runs/occupancy/seed_0/log.txt").find("exploded"),
            std::string::npos);

  const std::string md = test::read_text(out_ / "experiment.md");
  const fs::path log = out_ / "runs/occupancy/seed_1/log.txt";
  EXPECT_NE(md.find("occupancy seed 1"), std::string::npos) << md;
  EXPECT_NE(md.find("failed: exit status 1; log: " + log.string()), std::string::npos) << md;
  EXPECT_NE(md.find("bircher seed 0"), std::string::npos) << md;
  EXPECT_NE(md.find("configuration error"), std::string::npos) << md;
  EXPECT_NE(md.find("bircher seed 1"), std::string::npos) << md;
  EXPECT_NE(md.find("not run"), std::string::npos) << md;
  EXPECT_NE(md.find("| semantic_uniform | 2 |"), std::string::npos) << md;
}

TEST_F(ExperimentCommandTest, AStopWritesTheReportOfWhatIsComplete) {
  options_.methods = "frontier_vessel";
  options_.seeds = "0-3";
  test::write_run(
      temp_, "exp", "frontier_vessel", 2,
      test::metrics_csv({{0, 9, 0, 1, 1, 0, 0, 0, 10}, {1, 8, 2, 2, 2, 0.5, 0.5, 20, 30}}),
      test::summary_json(0.5, 0.5, "iterations", 1));
  const ExperimentOutcome outcome = run([] { return true; });
  EXPECT_TRUE(outcome.stopped);
  EXPECT_EQ(outcome.skipped, 1u);
  EXPECT_EQ(outcome.completed, 0u);
  EXPECT_EQ(outcome.not_run, 3u);
  EXPECT_FALSE(outcome.report_has_failures);
  EXPECT_FALSE(fs::exists(out_ / "runs/frontier_vessel/seed_0"));
  const std::string md = test::read_text(out_ / "experiment.md");
  EXPECT_NE(md.find("| frontier_vessel | 1 | 20.0 | 30.0 |"), std::string::npos) << md;
}

TEST_F(ExperimentCommandTest, RejectsBadOptions) {
  ExperimentOptions bad = options_;
  bad.iterations = 0;
  EXPECT_THROW((void)run_experiment(global_, bad, {}), UsageError);
  bad = options_;
  bad.jobs = 0;
  EXPECT_THROW((void)run_experiment(global_, bad, {}), UsageError);
  bad = options_;
  bad.methods = "nope";
  EXPECT_THROW((void)run_experiment(global_, bad, {}), UsageError);
  bad = options_;
  bad.seeds = "3-1";
  EXPECT_THROW((void)run_experiment(global_, bad, {}), UsageError);
  bad = options_;
  bad.reference_path_m = 0.0;
  EXPECT_THROW((void)run_experiment(global_, bad, {}), UsageError);
  bad = options_;
  bad.out.clear();
  EXPECT_THROW((void)run_experiment(global_, bad, {}), UsageError);
  EXPECT_FALSE(fs::exists(out_));
}

// -- the real CLI ------------------------------------------------------------------------------

class ExperimentCliTest : public test::CliTest {};

TEST_F(ExperimentCliTest, UnknownMethodOrBadSeedsIsAUsageError) {
  EXPECT_EQ(run("experiment --out " + (dir_ / "exp").string() + " --methods frontier"), 2);
  EXPECT_NE(log().find("frontier"), std::string::npos) << log();
  EXPECT_EQ(run("experiment --out " + (dir_ / "exp").string() + " --seeds 9-1"), 2);
  EXPECT_NE(log().find("9-1"), std::string::npos) << log();
  EXPECT_EQ(run("experiment --seeds 0-1"), 2);  // no --out
}

TEST_F(ExperimentCliTest, MergeCombinesRunsFromSeveralDirectories) {
  const auto metrics =
      test::metrics_csv({{0, 9, 0, 1, 1, 0, 0, 0, 10}, {1, 8, 2, 2, 2, 0.5, 0.96, 20, 30}});
  test::write_run(temp_, "a", "bircher", 0, metrics, test::summary_json(0.96, 0.5));
  test::write_run(temp_, "b", "bircher", 1, metrics, test::summary_json(0.96, 0.5));
  test::write_run(temp_, "c", "occupancy", 0, metrics, test::summary_json(0.96, 0.5));
  const fs::path out = dir_ / "a";
  ASSERT_EQ(run("experiment merge --out " + out.string() + " --input " + (dir_ / "b").string() +
                " --input " + (dir_ / "c").string()),
            0)
      << log();
  const std::string md = test::read_text(out / "experiment.md");
  EXPECT_NE(md.find("| bircher | 2 | 20.0 ± 0.0 | 30.0 ± 0.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| occupancy | 1 |"), std::string::npos) << md;
  EXPECT_TRUE(fs::is_regular_file(out / "timing.csv"));

  test::write_run(temp_, "c", "occupancy", 1, "iteration\n0\n", test::summary_json(0.9, 0.5));
  EXPECT_EQ(run("experiment merge --out " + out.string() + " --input " + (dir_ / "c").string()), 1);
  EXPECT_NE(test::read_text(out / "experiment.md").find("unreadable"), std::string::npos);
  EXPECT_EQ(run("experiment merge --out " + out.string() + " --input " + (dir_ / "nope").string()),
            2);
}

TEST_F(ExperimentCliTest, MergeTakesTheReferencePathAndTheIterationCap) {
  // Seed 0 reaches 95 % of the observable vessel at iteration 1 (4 m); seed 1 ends stuck
  // without reaching it, so it counts as the cap given to merge.
  test::write_run(temp_, "a", "bircher", 0,
                  test::observable_metrics_csv({{0, 0, 0, 0, 0.1, 0.1}, {1, 2, 4, 5, 0.96, 0.5}}),
                  test::summary_json(0.5, 0.5, "iterations", 1));
  test::write_run(temp_, "a", "bircher", 1,
                  test::observable_metrics_csv({{0, 0, 0, 0, 0.1, 0.1}, {1, 2, 4, 5, 0.5, 0.5}}),
                  test::summary_json(0.5, 0.5, "stuck", 1));
  const fs::path out = dir_ / "a";
  ASSERT_EQ(run("experiment merge --out " + out.string() + " --reference-path 2.5 --iterations 9"),
            0)
      << log();
  const std::string md = test::read_text(out / "experiment.md");
  // Iterations 1 and 9 -> 5; the path of seed 0 alone, 4 m = 1.6 x 2.5 m.
  EXPECT_NE(md.find("| bircher | 2 | 1 / 2 | 5 | 4.0 | 2.0 | 1.60 x L* |"), std::string::npos)
      << md;
  EXPECT_EQ(run("experiment merge --out " + out.string() + " --reference-path 0"), 2);
  EXPECT_EQ(run("experiment merge --out " + out.string() + " --iterations -1"), 2);
  EXPECT_EQ(run("experiment --out " + out.string() + " --reference-path -3"), 2);
}

// -- --print-jobs ------------------------------------------------------------------------------

TEST(ExperimentJobs, ShellQuoteKeepsEveryWordWhole) {
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("$HOME;`x`"), "'$HOME;`x`'");
}

TEST_F(ExperimentCommandTest, PrintedJobsRunAnywhereAndMergeIntoTheReportThePoolWrites) {
  options_.methods = "semantic_uniform,semantic_vessel";
  options_.seeds = "0-1";
  // The pool's report, for comparison.
  ExperimentOptions pool = options_;
  pool.out = temp_.path() / "pool";
  pool.jobs = 2;
  ASSERT_EQ(run_experiment(global_, pool, [] { return false; }).completed, 4u);

  const std::vector<std::string> jobs = experiment_job_commands(global_, options_);
  ASSERT_EQ(jobs.size(), 4u);
  const std::string dir = fs::absolute(out_ / "runs/semantic_vessel/seed_1").string();
  EXPECT_EQ(jobs[3].rfind("mkdir -p '" + dir + "' && '" + fs::absolute(program_).string() + "'", 0),
            0u)
      << jobs[3];
  EXPECT_NE(jobs[3].find("'--config' '" + fs::absolute("my.yaml").string() + "'"),
            std::string::npos)
      << jobs[3];
  EXPECT_NE(jobs[3].find("'--set' 'camera.hfov_deg=80'"), std::string::npos) << jobs[3];
  EXPECT_NE(jobs[3].find("'run' '--mode' 'sequential' '--seed' '1' '--iterations' '3'"),
            std::string::npos)
      << jobs[3];
  const std::string log = " > '" + dir + "/log.txt' 2>&1";
  ASSERT_GT(jobs[3].size(), log.size());
  EXPECT_EQ(jobs[3].substr(jobs[3].size() - log.size()), log) << jobs[3];

  // Run from another directory, as a job runner would, then merge; complete runs are not
  // printed again.
  for (const std::string& job : jobs) {
    ASSERT_EQ(std::system(("cd / && " + job).c_str()), 0) << job;
  }
  EXPECT_TRUE(experiment_job_commands(global_, options_).empty());
  const std::string merge = std::string(SEMEX_CLI_PATH) + " experiment merge --out " +
                            out_.string() + " > " + (temp_.path() / "merge.log").string() + " 2>&1";
  ASSERT_EQ(std::system(merge.c_str()), 0) << test::read_text(temp_.path() / "merge.log");
  for (const char* file : {"experiment.md", "runs.csv", "coverage.csv", "gain.csv", "occupancy.csv",
                           "timing.csv", "target_coverage.csv", "curves.csv"}) {
    EXPECT_EQ(test::read_text(out_ / file), test::read_text(pool.out / file)) << file;
  }
}

}  // namespace
}  // namespace semex::app
