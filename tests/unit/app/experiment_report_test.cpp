// The experiment report on hand-made run directories: metrics.csv parsing and its errors
// (file and line named), per-run and per-method numbers against hand-computed means,
// standard deviations and planning percentiles, the targets on the observable coverage
// (iterations, path and time at the crossing row, a seed that never reaches one counting as
// its cap, the multiple of L*), runs of different lengths, incomplete and unreadable runs,
// duplicates across merged roots, and the written files.

#include "pipeline/app/experiment_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "semex/core/errors.hpp"
#include "support/error_message.hpp"
#include "support/file_text.hpp"
#include "support/temp_dir.hpp"
#include "unit/app/run_dir_fixture.hpp"

namespace semex::app {
namespace {

using test::io_error_of;

namespace fs = std::filesystem;
using test::metrics_csv;
using test::MetricsRow;
using test::observable_metrics_csv;
using test::ObservableRow;
using test::summary_json;
using test::write_run;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Method "A", seed 0: 4 rows, reaches 95 % of the vessel at iteration 2.
//   planning (it >= 1) 100, 110, 120 -> 110; mapping 150, 160, 170 -> 160; gain 4, 2, 0 -> 2;
//   occupied_total (all rows) 10, 20, 30, 40 -> 25; occupied_vessel 1, 2, 3, 4 -> 2.5.
const std::vector<MetricsRow> kSeed0 = {
    {0, 100, kNan, 10, 1, 0.00, 0.00, 0, 50},
    {1, 80, 4, 20, 2, 0.30, 0.50, 100, 150},
    {2, 60, 2, 30, 3, 0.50, 0.96, 110, 160},
    {3, 50, 0, 40, 4, 0.60, 0.97, 120, 170},
};
// Method "A", seed 1: shorter (3 rows), never reaches 95 % (best 0.9).
//   planning 130, 150 -> 140; mapping 180, 200 -> 190; gain 6, nan -> 6; occupied 0, 10, 20
//   -> 10; occupied_vessel 0, 1, 2 -> 1.
const std::vector<MetricsRow> kSeed1 = {
    {0, 120, kNan, 0, 0, 0.00, 0.00, 0, 70},
    {1, 90, 6, 10, 1, 0.20, 0.40, 130, 180},
    {2, 70, kNan, 20, 2, 0.40, 0.90, 150, 200},
};

class ExperimentReportTest : public ::testing::Test {
 protected:
  void write_standard_runs() {
    write_run(temp_, "exp", "A", 0, metrics_csv(kSeed0), summary_json(0.97, 0.6));
    write_run(temp_, "exp", "A", 1, metrics_csv(kSeed1), summary_json(0.9, 0.4, "stuck", 2));
    // Method B, seed 5: reaches 95 % at iteration 1.
    write_run(
        temp_, "exp", "B", 5,
        metrics_csv({{0, 10, kNan, 1, 1, 0.1, 0.1, 0, 10}, {1, 5, 1, 2, 2, 0.9, 0.99, 10, 20}}),
        summary_json(0.99, 0.9, "done", 1));
  }
  [[nodiscard]] const MethodResult& method(const ExperimentReport& r, const std::string& name) {
    for (const MethodResult& m : r.methods) {
      if (m.name == name) return m;
    }
    throw std::runtime_error("no method " + name);
  }

  test::TempDir temp_;
  const fs::path root_ = temp_.path() / "exp";
};

// -- metrics.csv ------------------------------------------------------------------------------

TEST_F(ExperimentReportTest, ReadsMetricsByHeaderName) {
  const fs::path file = temp_.write("m.csv",
                                    "mapping_ms,iteration,planning_ms,view_gain,"
                                    "entropy_total,occupied_total,coverage_total,"
                                    "coverage_vessel,occupied_vessel,action,render_ms,"
                                    "coverage_observable_total,coverage_observable_vessel\n"
                                    "5,0,0,nan,9,1,0.1,0.2,1,turn,3,0.2,0.4\r\n"
                                    "\n"
                                    "6,1,7,-nan,8,2,0.2,0.3,2,planned,4,0.4,0.6\n");
  const MetricsTable t = read_metrics_csv(file);
  // A column beyond the contract may hold text: NaN there, not an error.
  EXPECT_TRUE(std::isnan(t.column("action")[0]));
  EXPECT_EQ(t.column("render_ms"), (std::vector<double>{3, 4}));
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.column("mapping_ms"), (std::vector<double>{5, 6}));
  EXPECT_EQ(t.column("planning_ms"), (std::vector<double>{0, 7}));
  EXPECT_TRUE(std::isnan(t.column("view_gain")[1]));
  // coverage_observable_<class> is a measure of its own, not a class "observable_vessel".
  EXPECT_EQ(t.classes_of("coverage_"), (std::vector<std::string>{"vessel"}));
  EXPECT_EQ(t.classes_of("coverage_observable_"), (std::vector<std::string>{"vessel"}));
  EXPECT_EQ(t.column("coverage_observable_vessel"), (std::vector<double>{0.4, 0.6}));
  EXPECT_EQ(t.find("nodes"), nullptr);
}

TEST_F(ExperimentReportTest, MalformedMetricsNameTheFileAndLine) {
  const std::string header = std::string(test::kMetricsHeader) + "\n";
  const std::string good_row = "0,0,0,1,1,1,1,1,1,1,0,1,1,0.5,0,0.1,0.5,0,10,4\n";
  const fs::path not_number = temp_.write(
      "a/metrics.csv", header + good_row + "1,0,0,1,1,1,abc,1,1,1,0,1,1,0.5,0,0.1,0.5,0,10,4\n");
  std::string message = io_error_of([&] { (void)read_metrics_csv(not_number); });
  EXPECT_NE(message.find(not_number.string() + ":3:"), std::string::npos) << message;
  EXPECT_NE(message.find("'view_gain'"), std::string::npos) << message;
  EXPECT_NE(message.find("'abc'"), std::string::npos) << message;

  const fs::path short_row = temp_.write("b/metrics.csv", header + good_row + "1,2,3\n");
  message = io_error_of([&] { (void)read_metrics_csv(short_row); });
  EXPECT_NE(message.find(short_row.string() + ":3:"), std::string::npos) << message;
  EXPECT_NE(message.find("3 fields"), std::string::npos) << message;

  const fs::path backwards = temp_.write("c/metrics.csv", header + good_row + good_row);
  message = io_error_of([&] { (void)read_metrics_csv(backwards); });
  EXPECT_NE(message.find(backwards.string() + ":3:"), std::string::npos) << message;
  EXPECT_NE(message.find("iteration"), std::string::npos) << message;

  const fs::path no_gain = temp_.write("d/metrics.csv", "iteration,planning_ms\n0,0\n");
  message = io_error_of([&] { (void)read_metrics_csv(no_gain); });
  EXPECT_NE(message.find(no_gain.string() + ":1:"), std::string::npos) << message;

  const fs::path empty = temp_.write("e/metrics.csv", "");
  EXPECT_NE(io_error_of([&] { (void)read_metrics_csv(empty); }).find("empty"), std::string::npos);
  EXPECT_NE(io_error_of([&] {
              (void)read_metrics_csv(temp_.path() / "missing.csv");
            }).find("missing.csv"),
            std::string::npos);
}

TEST_F(ExperimentReportTest, SummaryWithoutAKeyNamesFileAndKey) {
  const fs::path dir = write_run(temp_, "exp", "A", 0, metrics_csv(kSeed0),
                                 "{\"iterations\": 3, \"termination\": \"done\"}");
  const std::string message = io_error_of([&] { (void)load_run({"A", 0, dir}); });
  EXPECT_NE(message.find((dir / "summary.json").string()), std::string::npos) << message;
  EXPECT_NE(message.find("'path_length_m'"), std::string::npos) << message;
}

// -- statistics -------------------------------------------------------------------------------

TEST(ExperimentStatistics, MeanSampleStdAndMedianSkipNan) {
  const Stat s = mean_and_std({2, 4, kNan, 9});
  EXPECT_EQ(s.n, 3u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(((9.0 + 1.0 + 16.0) / 2.0)));  // n - 1 = 2
  EXPECT_TRUE(std::isnan(mean_and_std({7}).std));
  EXPECT_EQ(mean_and_std({kNan}).n, 0u);
  EXPECT_DOUBLE_EQ(median_of({5, 1, 3}), 3.0);
  EXPECT_DOUBLE_EQ(median_of({4, 1, 3, kNan, 2}), 2.5);
  EXPECT_TRUE(std::isnan(median_of({})));
}

TEST(ExperimentStatistics, PercentileInterpolatesBetweenTheClosestRanks) {
  std::vector<double> one_to_101;
  for (int v = 101; v >= 1; --v) one_to_101.push_back(v);    // unsorted on purpose
  EXPECT_DOUBLE_EQ(percentile_of(one_to_101, 0.99), 100.0);  // rank 0.99 * 100 = 99
  // 0..10: rank 0.99 * 10 = 9.9, between 9 and 10.
  EXPECT_NEAR(percentile_of({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.99), 9.9, 1e-12);
  // 10, 20, 30, 1000: rank 2.97, 30 + 0.97 * 970 = 970.9; NaN (a missing value) left out.
  EXPECT_NEAR(percentile_of({1000, kNan, 20, 10, 30}, 0.99), 970.9, 1e-9);
  EXPECT_DOUBLE_EQ(percentile_of({4, 1, 3, 2}, 0.5), median_of({4, 1, 3, 2}));
  EXPECT_DOUBLE_EQ(percentile_of({7}, 0.99), 7.0);
  EXPECT_DOUBLE_EQ(percentile_of({3, 1, 2}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile_of({3, 1, 2}, 1.0), 3.0);
  EXPECT_TRUE(std::isnan(percentile_of({kNan}, 0.99)));
}

// -- aggregation ------------------------------------------------------------------------------

TEST_F(ExperimentReportTest, PerRunNumbersMatchHandComputedValues) {
  write_standard_runs();
  const RunData run = load_run({"A", 0, root_ / "runs/A/seed_0"});
  EXPECT_EQ(run.termination, "iterations");
  EXPECT_DOUBLE_EQ(run.path_length_m, 12.5);
  const RunScalars s = run_scalars(run, {"sky", "floor", "vessel"}, ReportOptions{});
  EXPECT_DOUBLE_EQ(s.planning_ms, 110.0);  // iteration 0's 0 ms left out
  EXPECT_DOUBLE_EQ(s.mapping_ms, 160.0);
  EXPECT_DOUBLE_EQ(s.view_gain, 2.0);
  EXPECT_DOUBLE_EQ(s.occupied_total, 25.0);
  EXPECT_DOUBLE_EQ(s.occupied[2], 2.5);
  EXPECT_DOUBLE_EQ(s.occupied[1], 1.0);
  EXPECT_DOUBLE_EQ(s.coverage[2], 0.97);  // final, from summary.json
  EXPECT_DOUBLE_EQ(s.coverage_total, 0.6);
  // No coverage_observable_* columns (a run written before them): the targets are not
  // measured, rather than never reached.
  EXPECT_FALSE(s.class_target.measured);
  EXPECT_FALSE(s.total_target.measured);
  EXPECT_DOUBLE_EQ(s.iteration_cap, 3.0);  // it ran out: its own iterations
}

TEST_F(ExperimentReportTest, MethodsAggregateMeanStdAndPlanningPercentiles) {
  write_standard_runs();
  ReportOptions options;
  options.method_order = {"B", "A"};
  const ExperimentReport r = collect_experiment({root_}, options);
  ASSERT_EQ(r.methods.size(), 2u);
  EXPECT_EQ(r.methods[0].name, "B");  // the given order, not alphabetical
  EXPECT_EQ(r.classes, (std::vector<std::string>{"sky", "floor", "vessel"}));
  EXPECT_TRUE(r.issues.empty());

  const MethodResult& a = method(r, "A");
  ASSERT_EQ(a.runs.size(), 2u);
  const double sd15 = std::sqrt(2.0 * 15.0 * 15.0);  // two values 15 from their mean, n - 1 = 1
  EXPECT_DOUBLE_EQ(a.planning_ms.mean, 125.0);
  EXPECT_NEAR(a.planning_ms.std, sd15, 1e-9);
  EXPECT_DOUBLE_EQ(a.mapping_ms.mean, 175.0);
  EXPECT_NEAR(a.mapping_ms.std, sd15, 1e-9);
  EXPECT_DOUBLE_EQ(a.view_gain.mean, 4.0);
  EXPECT_NEAR(a.view_gain.std, std::sqrt(8.0), 1e-9);
  EXPECT_DOUBLE_EQ(a.occupied_total.mean, 17.5);
  EXPECT_DOUBLE_EQ(a.occupied[2].mean, 1.75);
  EXPECT_DOUBLE_EQ(a.coverage[2].mean, (0.97 + 0.9) / 2);
  EXPECT_NEAR(a.coverage_total.mean, 0.5, 1e-12);
  // Planning over every iteration >= 1 of both runs: 100, 110, 120, 130, 150. The p99's rank
  // is 0.99 * 4 = 3.96: 130 + 0.96 * (150 - 130).
  EXPECT_DOUBLE_EQ(a.planning_ms_median, 120.0);
  EXPECT_NEAR(a.planning_ms_p99, 149.2, 1e-9);
  EXPECT_EQ(a.class_target.runs, 0u);  // no observable columns in these runs
  EXPECT_EQ(a.terminations.at("iterations"), 1u);
  EXPECT_EQ(a.terminations.at("stuck"), 1u);

  const MethodResult& b = method(r, "B");
  EXPECT_DOUBLE_EQ(b.planning_ms_median, 10.0);
  EXPECT_DOUBLE_EQ(b.planning_ms_p99, 10.0);
  EXPECT_EQ(b.planning_ms.n, 1u);
  EXPECT_TRUE(std::isnan(b.planning_ms.std));  // one run: no spread
}

TEST_F(ExperimentReportTest, CurvesAverageEachIterationOverTheRunsThatHaveIt) {
  write_standard_runs();
  const ExperimentReport r = collect_experiment({root_}, {});
  const std::vector<CurvePoint>& c = method(r, "A").curves.at("coverage_vessel");
  ASSERT_EQ(c.size(), 4u);  // iterations 0..3; seed 1 stops at 2
  EXPECT_EQ(c[1].runs, 2u);
  EXPECT_DOUBLE_EQ(c[1].mean, 0.45);
  EXPECT_DOUBLE_EQ(c[1].min, 0.4);
  EXPECT_DOUBLE_EQ(c[1].max, 0.5);
  EXPECT_NEAR(c[2].mean, 0.93, 1e-12);
  EXPECT_EQ(c[3].runs, 1u);
  EXPECT_DOUBLE_EQ(c[3].mean, 0.97);
  const std::vector<CurvePoint>& e = method(r, "A").curves.at("entropy_total");
  EXPECT_DOUBLE_EQ(e[0].mean, 110.0);
  EXPECT_TRUE(method(r, "A").curves.count("coverage_total") == 1);
}

// Method "F", three seeds with known crossings of the observable targets (vessel >= 0.95,
// total >= 0.90):
//   seed 0 ran out at 3: vessel at iteration 2 (7.5 m, 4 s), total at 3 (9 m, 6 s);
//   seed 1 ran out at 4: vessel never (best 0.94, counts as its cap 4), total at 4 (12 m, 8 s);
//   seed 2 ended complete at 2, reaching neither: it counts as the experiment's cap.
class ObservableTargetTest : public ExperimentReportTest {
 protected:
  void write_target_runs() {
    write_run(temp_, "exp", "F", 0,
              observable_metrics_csv({{0, 0.0, 0.0, 0, 0.10, 0.10},
                                      {1, 2.0, 4.0, 10, 0.60, 0.50},
                                      {2, 4.0, 7.5, 20, 0.95, 0.80},
                                      {3, 6.0, 9.0, 30, 0.99, 0.90}}),
              summary_json(0.5, 0.5, "iterations", 3));
    write_run(temp_, "exp", "F", 1,
              observable_metrics_csv({{0, 0.0, 0.0, 0, 0.10, 0.10},
                                      {1, 2.0, 3.0, 40, 0.50, 0.40},
                                      {2, 4.0, 6.0, 50, kNan, 0.60},
                                      {3, 6.0, 9.0, 60, 0.90, 0.89},
                                      {4, 8.0, 12.0, 70, 0.94, 0.91}}),
              summary_json(0.5, 0.5, "iterations", 4));
    write_run(temp_, "exp", "F", 2,
              observable_metrics_csv({{0, 0.0, 0.0, 0, 0.10, 0.10},
                                      {1, 2.0, 5.0, 80, 0.30, 0.20},
                                      {2, 4.0, 10.0, 90, 0.40, 0.30}}),
              summary_json(0.5, 0.5, "complete", 2));
  }
};

TEST_F(ObservableTargetTest, TheCrossingRowGivesIterationPathAndTime) {
  write_target_runs();
  const RunData run = load_run({"F", 0, root_ / "runs/F/seed_0"});
  const RunScalars s = run_scalars(run, {"sky", "floor", "vessel"}, ReportOptions{});
  ASSERT_TRUE(s.class_target.measured);
  ASSERT_TRUE(s.class_target.iteration.has_value());
  EXPECT_DOUBLE_EQ(*s.class_target.iteration, 2.0);  // 0.95 itself counts
  EXPECT_DOUBLE_EQ(s.class_target.path_length_m, 7.5);
  EXPECT_DOUBLE_EQ(s.class_target.sim_time_s, 4.0);
  ASSERT_TRUE(s.total_target.iteration.has_value());
  EXPECT_DOUBLE_EQ(*s.total_target.iteration, 3.0);
  EXPECT_DOUBLE_EQ(s.total_target.path_length_m, 9.0);
  EXPECT_DOUBLE_EQ(s.total_target.sim_time_s, 6.0);

  const RunScalars never = run_scalars(load_run({"F", 1, root_ / "runs/F/seed_1"}),
                                       {"sky", "floor", "vessel"}, ReportOptions{});
  EXPECT_TRUE(never.class_target.measured);
  EXPECT_FALSE(never.class_target.iteration.has_value());
  EXPECT_TRUE(std::isnan(never.class_target.path_length_m));
  EXPECT_DOUBLE_EQ(never.iteration_cap, 4.0);
}

TEST_F(ObservableTargetTest, ASeedThatNeverReachesCountsAsTheCap) {
  write_target_runs();
  ReportOptions options;
  options.iteration_cap = 10;  // `semex experiment --iterations 10`
  const ExperimentReport r = collect_experiment({root_}, options);
  const MethodResult& f = method(r, "F");
  EXPECT_DOUBLE_EQ(f.runs[1].iteration_cap, 4.0);   // ran out: its own
  EXPECT_DOUBLE_EQ(f.runs[2].iteration_cap, 10.0);  // complete early: the experiment's
  // Vessel: iterations 2, 4 (cap), 10 (cap) -> median 4; path and time of seed 0 alone.
  EXPECT_EQ(f.class_target.runs, 3u);
  EXPECT_EQ(f.class_target.reached, 1u);
  EXPECT_DOUBLE_EQ(f.class_target.median_iterations, 4.0);
  EXPECT_DOUBLE_EQ(f.class_target.median_path_m, 7.5);
  EXPECT_DOUBLE_EQ(f.class_target.median_sim_time_s, 4.0);
  EXPECT_TRUE(std::isnan(f.class_target.path_over_reference));  // no reference given
  // Total: 3, 4, 10 (cap) -> 4; path (9 + 12) / 2, time (6 + 8) / 2 over the two that reached.
  EXPECT_EQ(f.total_target.reached, 2u);
  EXPECT_DOUBLE_EQ(f.total_target.median_iterations, 4.0);
  EXPECT_DOUBLE_EQ(f.total_target.median_path_m, 10.5);
  EXPECT_DOUBLE_EQ(f.total_target.median_sim_time_s, 7.0);

  const fs::path out = temp_.path() / "report";
  write_experiment_report(out, r);
  const std::string md = test::read_text(out / "experiment.md");
  EXPECT_NE(md.find("**coverage_observable_vessel>=0.95**"), std::string::npos) << md;
  EXPECT_NE(md.find("| F | 3 | 1 / 3 | 4 | 7.5 | 4.0 |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| F | 3 | 2 / 3 | 4 | 10.5 | 7.0 |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("iteration cap (10)"), std::string::npos) << md;
  EXPECT_EQ(md.find("L*"), std::string::npos) << md;  // no reference: no column
  const std::string csv = test::read_text(out / "target_coverage.csv");
  EXPECT_EQ(csv,
            "method,target,reached,runs,median_iterations,median_path_m,median_sim_time_s,"
            "path_over_reference\n"
            "F,coverage_observable_vessel>=0.95,1,3,4,7.5,4,nan\n"
            "F,coverage_observable_total>=0.9,2,3,4,10.5,7,nan\n");
  const std::string runs = test::read_text(out / "runs.csv");
  EXPECT_NE(runs.find(",coverage_total,iteration_cap,target_class_iteration,target_class_path_m,"
                      "target_class_sim_time_s,target_total_iteration,target_total_path_m,"
                      "target_total_sim_time_s,"),
            std::string::npos)
      << runs;
  EXPECT_NE(runs.find(",3,2,7.5,4,3,9,6,"), std::string::npos) << runs;             // seed 0
  EXPECT_NE(runs.find(",10,nan,nan,nan,nan,nan,nan,"), std::string::npos) << runs;  // seed 2
}

TEST_F(ObservableTargetTest, WithoutAGivenCapTheLongestRunThatRanOutSetsIt) {
  // `semex experiment merge` without --iterations: seeds 0 and 1 ran out at 3 and 4.
  write_target_runs();
  const ExperimentReport r = collect_experiment({root_}, {});
  ASSERT_TRUE(r.options.iteration_cap.has_value());
  EXPECT_DOUBLE_EQ(*r.options.iteration_cap, 4.0);
  const MethodResult& f = method(r, "F");
  EXPECT_DOUBLE_EQ(f.runs[2].iteration_cap, 4.0);
  EXPECT_DOUBLE_EQ(f.class_target.median_iterations, 4.0);  // 2, 4, 4
  EXPECT_DOUBLE_EQ(f.total_target.median_iterations, 4.0);  // 3, 4, 4
}

TEST_F(ObservableTargetTest, TheReferencePathGivesTheMultipleOfLStar) {
  write_target_runs();
  ReportOptions options;
  options.reference_path_m = 5.0;
  const ExperimentReport r = collect_experiment({root_}, options);
  // The vessel target's median path, 7.5 m, over L* = 5 m.
  EXPECT_DOUBLE_EQ(method(r, "F").class_target.path_over_reference, 1.5);
  EXPECT_TRUE(std::isnan(method(r, "F").total_target.path_over_reference));
  const std::string md = experiment_markdown(r);
  EXPECT_NE(md.find("L* = 5.0 m"), std::string::npos) << md;
  EXPECT_NE(md.find("| median sim time s | path / L* |"), std::string::npos) << md;
  EXPECT_NE(md.find("| F | 3 | 1 / 3 | 4 | 7.5 | 4.0 | 1.50 x L* |\n"), std::string::npos) << md;
  // The total target's table has no L* column.
  EXPECT_NE(md.find("| F | 3 | 2 / 3 | 4 | 10.5 | 7.0 |\n"), std::string::npos) << md;
  const fs::path out = temp_.path() / "report";
  write_experiment_report(out, r);
  EXPECT_NE(test::read_text(out / "target_coverage.csv")
                .find("F,coverage_observable_vessel>=0.95,1,3,4,7.5,4,1.5\n"),
            std::string::npos);
}

TEST_F(ObservableTargetTest, NoSeedReachingGivesTheCapAndNoPath) {
  write_run(temp_, "exp", "G", 0,
            observable_metrics_csv({{0, 0.0, 0.0, 0, 0.1, 0.1}, {1, 2.0, 3.0, 5, 0.5, 0.5}}),
            summary_json(0.5, 0.5, "iterations", 1));
  write_run(temp_, "exp", "G", 1,
            observable_metrics_csv({{0, 0.0, 0.0, 0, 0.1, 0.1}, {1, 2.0, 3.0, 5, 0.6, 0.6}}),
            summary_json(0.5, 0.5, "stuck", 1));
  // A run written before the observable columns measures neither target.
  write_run(temp_, "exp", "Old", 0, metrics_csv(kSeed1), summary_json(0.9, 0.4));
  ReportOptions options;
  options.iteration_cap = 2000;
  options.reference_path_m = 600.0;
  const ExperimentReport r = collect_experiment({root_}, options);
  const MethodResult& g = method(r, "G");
  EXPECT_EQ(g.class_target.reached, 0u);
  EXPECT_DOUBLE_EQ(g.class_target.median_iterations, 0.5 * (1.0 + 2000.0));
  EXPECT_TRUE(std::isnan(g.class_target.median_path_m));
  EXPECT_TRUE(std::isnan(g.class_target.path_over_reference));
  const std::string md = experiment_markdown(r);
  EXPECT_NE(md.find("| G | 2 | 0 / 2 | 1000.5 | n/a | n/a | n/a |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| Old | 1 | 0 / 0 | n/a | n/a | n/a | n/a |\n"), std::string::npos) << md;
}

TEST_F(ExperimentReportTest, IncompleteStoppedAndUnreadableRunsAreIssuesNotData) {
  write_standard_runs();
  write_run(temp_, "exp", "A", 2, metrics_csv(kSeed0), "");  // running
  write_run(temp_, "exp", "A", 3, metrics_csv(kSeed0), summary_json(1, 1, "stopped"));
  write_run(temp_, "exp", "A", 4, "iteration\n0\n", summary_json(1, 1));  // bad CSV
  temp_.write("exp/runs/A/not_a_seed/metrics.csv", "ignored");
  const ExperimentReport r = collect_experiment({root_}, {});
  EXPECT_EQ(method(r, "A").runs.size(), 2u);
  ASSERT_EQ(r.issues.size(), 3u);
  EXPECT_EQ(r.issues[0].where.seed, 2u);
  EXPECT_NE(r.issues[0].problem.find("no summary.json"), std::string::npos);
  EXPECT_FALSE(r.issues[0].is_failure);
  EXPECT_NE(r.issues[1].problem.find("stopped"), std::string::npos);
  EXPECT_FALSE(r.issues[1].is_failure);
  EXPECT_NE(r.issues[2].problem.find("metrics.csv:1"), std::string::npos) << r.issues[2].problem;
  EXPECT_TRUE(r.issues[2].is_failure);
  EXPECT_TRUE(r.has_failures());
  EXPECT_TRUE(run_incomplete_reason(root_ / "runs/A/seed_3").has_value());
  EXPECT_FALSE(run_incomplete_reason(root_ / "runs/A/seed_0").has_value());
}

TEST_F(ExperimentReportTest, ARunWhoseOutputsFailedIsNotComplete) {
  // `semex run` lists in summary.json what it could not write: such a run is run again.
  write_run(temp_, "exp", "A", 5, metrics_csv(kSeed0), summary_json(1, 1));
  const fs::path summary = root_ / "runs/A/seed_5/summary.json";
  nlohmann::json doc = nlohmann::json::parse(test::read_text(summary));
  EXPECT_FALSE(run_incomplete_reason(summary.parent_path()).has_value());
  doc["outputs_failed"] = {"map.png: cannot encode"};
  temp_.write("exp/runs/A/seed_5/summary.json", doc.dump());
  const std::optional<std::string> reason = run_incomplete_reason(summary.parent_path());
  ASSERT_TRUE(reason.has_value());
  EXPECT_NE(reason->find("map.png"), std::string::npos) << *reason;
  doc["outputs_failed"] = nlohmann::json::array();
  temp_.write("exp/runs/A/seed_5/summary.json", doc.dump());
  EXPECT_FALSE(run_incomplete_reason(summary.parent_path()).has_value());
}

TEST_F(ExperimentReportTest, MergedRootsTakeEachRunOnceAndPreferTheCompleteCopy) {
  write_run(temp_, "here", "A", 0, metrics_csv(kSeed0), "");  // unfinished copy
  write_run(temp_, "there", "A", 0, metrics_csv(kSeed0), summary_json(0.97, 0.6));
  write_run(temp_, "there", "A", 1, metrics_csv(kSeed1), summary_json(0.9, 0.4));
  write_run(temp_, "elsewhere", "A", 1, metrics_csv(kSeed0), summary_json(0.97, 0.6));
  const std::vector<RunLocation> runs =
      find_runs({temp_.path() / "here", temp_.path() / "there", temp_.path() / "elsewhere",
                 temp_.path() / "does_not_exist"});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].dir, temp_.path() / "there/runs/A/seed_0");
  EXPECT_EQ(runs[1].dir, temp_.path() / "there/runs/A/seed_1");  // first complete one wins
}

TEST_F(ExperimentReportTest, AddIssueReplacesTheIssueOfTheSameRun) {
  ExperimentReport r;
  add_issue(r, {{"A", 0, "/x/runs/A/seed_0"}, "no summary.json", false});
  add_issue(r, {{"A", 0, "/x/runs/A/seed_0"}, "failed: exit status 1", true});
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_TRUE(r.issues[0].is_failure);
}

// -- files ------------------------------------------------------------------------------------

TEST_F(ExperimentReportTest, WritesMarkdownTablesAndPlots) {
  write_standard_runs();
  ReportOptions options;
  options.method_order = {"A", "B"};
  const ExperimentReport r = collect_experiment({root_}, options);
  const fs::path out = temp_.path() / "report";
  write_experiment_report(out, r);
  for (const char* name :
       {"experiment.md", "runs.csv", "timing.csv", "gain.csv", "occupancy.csv", "coverage.csv",
        "target_coverage.csv", "curves.csv", "coverage_sky.png", "coverage_floor.png",
        "coverage_vessel.png", "coverage_total.png", "entropy.png"}) {
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
  }
  const std::string md = test::read_text(out / "experiment.md");
  EXPECT_NE(md.find("| A | 2 | 125.0 ± 21.2 | 175.0 ± 21.2 | 120.0 | 149.2 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| B | 1 | 10.0 | 20.0 | 10.0 | 10.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("170.2 ms"), std::string::npos);
  EXPECT_NE(md.find("101.5 ms"), std::string::npos);
  const std::string timing = test::read_text(out / "timing.csv");
  EXPECT_EQ(timing.substr(0, timing.find('\n')),
            "method,runs,planning_ms_mean,planning_ms_std,mapping_ms_mean,mapping_ms_std,"
            "planning_ms_median,planning_ms_p99");
  EXPECT_NE(timing.find("\nA,2,125,21.21320343559"), std::string::npos) << timing;
  EXPECT_NE(timing.find(",120,149.2\n"), std::string::npos) << timing;
  EXPECT_NE(timing.find("\nB,1,10,nan,20,nan,10,10\n"), std::string::npos) << timing;
  const std::string curves = test::read_text(out / "curves.csv");
  EXPECT_NE(curves.find("\nA,coverage_vessel,1,2,0.45,0.4,0.5\n"), std::string::npos) << curves;
  const std::string runs = test::read_text(out / "runs.csv");
  EXPECT_NE(runs.find("\nA,1,stuck,2,12.5,140,190,6,10,"), std::string::npos) << runs;
}

TEST_F(ExperimentReportTest, ObservableCoverageGoesBesideTheRawOne) {
  write_standard_runs();
  // Seed 0 of A with the observable coverage in its summary; the others predate it.
  std::string summary = summary_json(0.97, 0.6);
  summary.replace(summary.rfind('}'), 1,
                  ", \"coverage_observable\": {\"sky\": null, \"floor\": 0.2, \"vessel\": 0.99}, "
                  "\"coverage_observable_total\": 0.8}");
  temp_.write("exp/runs/A/seed_0/summary.json", summary);
  const RunData run = load_run({"A", 0, root_ / "runs/A/seed_0"});
  EXPECT_DOUBLE_EQ(run.final_coverage_observable_total, 0.8);
  EXPECT_TRUE(std::isnan(run.final_coverage_observable.at("sky")));
  const ExperimentReport r = collect_experiment({root_}, {});
  const MethodResult& a = method(r, "A");
  EXPECT_DOUBLE_EQ(a.coverage_observable_total.mean, 0.8);  // the old run is left out
  EXPECT_EQ(a.coverage_observable_total.n, 1u);
  EXPECT_DOUBLE_EQ(a.coverage_observable[2].mean, 0.99);
  EXPECT_EQ(method(r, "B").coverage_observable_total.n, 0u);
  const fs::path out = temp_.path() / "report";
  write_experiment_report(out, r);
  const std::string md = test::read_text(out / "experiment.md");
  EXPECT_NE(md.find("Final coverage of the observable surface"), std::string::npos) << md;
  EXPECT_NE(md.find("| A | 2 | n/a | 0.200 | 0.990 | 0.800 |"), std::string::npos) << md;
  const std::string coverage = test::read_text(out / "coverage.csv");
  const std::string head = coverage.substr(0, coverage.find('\n'));
  EXPECT_NE(head.find(",coverage_observable_vessel_mean,coverage_observable_vessel_std,"),
            std::string::npos)
      << head;
  EXPECT_NE(head.find(",coverage_observable_total_mean,coverage_observable_total_std"),
            std::string::npos);
  const std::string runs = test::read_text(out / "runs.csv");
  EXPECT_NE(runs.find(",coverage_observable_vessel,coverage_observable_total\n"), std::string::npos)
      << runs;
  EXPECT_TRUE(fs::is_regular_file(out / "coverage_observable_total.png"));
  // The target class's observable coverage has a plot of its own, linked from the report.
  EXPECT_TRUE(fs::is_regular_file(out / "coverage_observable_vessel.png"));
  EXPECT_NE(md.find("(coverage_observable_vessel.png)"), std::string::npos) << md;
}

TEST_F(ExperimentReportTest, EmptyExperimentStillWritesAReport) {
  const fs::path out = temp_.path() / "empty";
  write_experiment_report(out, collect_experiment({out}, {}));
  EXPECT_NE(test::read_text(out / "experiment.md").find("No complete runs"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(out / "coverage_total.png"));
  EXPECT_TRUE(fs::is_regular_file(out / "entropy.png"));
}

}  // namespace
}  // namespace semex::app
