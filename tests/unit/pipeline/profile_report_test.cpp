// The profile report from hand-made recorder reports: profile.json's values (nulls where
// there are no samples), the targets met or not for each backend, the Markdown's lines, and
// the PNG plots (present, decodable, of the right size, also for empty data).

#include "profiling/report/profile_report.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

#include "profiling/recorder/stage_names.hpp"
#include "semex/io/line_plot.hpp"
#include "support/durations.hpp"
#include "support/temp_dir.hpp"

namespace semex::profiling {
namespace {

LatencySummary summary(std::uint64_t count, double p50_ms, double p95_ms, double p99_ms,
                       double max_ms) {
  LatencySummary s;
  s.count = count;
  s.kept = count;
  s.p50_ns = p50_ms * test::kNsPerMs;
  s.p95_ns = p95_ms * test::kNsPerMs;
  s.p99_ns = p99_ms * test::kNsPerMs;
  s.max_ns = static_cast<std::int64_t>(max_ms * test::kNsPerMs);
  s.min_ns = s.p50_ns > 0 ? test::kNsPerMs : 0;
  s.mean_ns = p50_ms * test::kNsPerMs;
  return s;
}

StageReport& stage(ProfileInputs& in, Stage s) {
  return in.recorder.stages[static_cast<std::size_t>(s)];
}

// An oracle run at 30 Hz for 60 s that meets every target. Planning and capture->plan have
// no samples for capture's queue wait (capture has no input queue).
ProfileInputs oracle_run() {
  ProfileInputs in;
  in.origin_ns = 1000 * test::kNsPerMs;
  const std::array<double, kStageCount> budgets = {33, 30, 10, 10, 30};
  for (std::size_t i = 0; i < kStageCount; ++i) {
    in.recorder.stages[i].name = std::string(kStageNames[i]);
    in.recorder.stages[i].budget_ns = static_cast<std::int64_t>(budgets[i] * test::kNsPerMs);
  }
  stage(in, Stage::kCapture).service = summary(1800, 1, 2, 3, 4);
  stage(in, Stage::kSegmentation).service = summary(1800, 20, 24, 28, 31);
  stage(in, Stage::kSegmentation).queue_wait = summary(1800, 0.5, 1, 2, 3);
  stage(in, Stage::kSegmentation).deadline_misses = 2;
  stage(in, Stage::kProjection).service = summary(1800, 5, 6, 7, 8);
  stage(in, Stage::kFusion).service = summary(1800, 4, 6, 8, 9);
  stage(in, Stage::kFusion).queue_wait = summary(1800, 0.25, 0.5, 1.5, 2);
  stage(in, Stage::kPlanning).service = summary(40, 12, 20, 25, 26);
  for (int i = 0; i < 5; ++i) stage(in, Stage::kFusion).service_bins.add(4 * test::kNsPerMs);
  stage(in, Stage::kFusion).service_bins.add(9 * test::kNsPerMs);
  in.recorder.capture_to_map = summary(1800, 30, 40, 45, 48);
  in.recorder.capture_to_map_series.recorded = 3;
  in.recorder.capture_to_map_series.series = {{1000 * test::kNsPerMs, 30 * test::kNsPerMs},
                                              {1033 * test::kNsPerMs, 45 * test::kNsPerMs},
                                              {1066 * test::kNsPerMs, 31 * test::kNsPerMs}};
  in.recorder.latencies["map_lock_wait"] = summary(40, 0.1, 0.2, 0.3, 0.4);
  QueueDepthReport q;
  q.name = "capture_to_segmentation";
  q.recorded = 3;
  q.max_depth = 2;
  q.mean_depth = 1.0;
  q.series = {{1000 * test::kNsPerMs, 0}, {1500 * test::kNsPerMs, 2}, {2000 * test::kNsPerMs, 1}};
  in.recorder.queues.push_back(q);
  in.captured = 1800;
  in.completed = 1790;
  in.dropped = 0;
  in.rejected = 4;
  in.in_flight = 6;
  in.rate_hz_requested = 30.0;
  in.rate_hz_achieved = 29.8;
  in.duration_s = 60.0;
  in.segmentation_backend = "oracle";
  in.thread_cpu_s = {{"fusion", 3.0}, {"main", 0.5}};
  return in;
}

const nlohmann::json& target(const nlohmann::json& j, const std::string& name) {
  for (const nlohmann::json& t : j.at("targets")) {
    if (t.at("name") == name) return t;
  }
  throw std::runtime_error("no target " + name);
}

TEST(ProfileReportTest, StagesHaveTheIssuesFieldsInMilliseconds) {
  const nlohmann::json j = profile_json(oracle_run());
  ASSERT_EQ(j.at("stages").size(), static_cast<std::size_t>(kStageCount));
  const nlohmann::json& fusion = j.at("stages").at("fusion");
  EXPECT_EQ(fusion.at("count"), 1800);
  EXPECT_DOUBLE_EQ(fusion.at("p50_ms").get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(fusion.at("p95_ms").get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(fusion.at("p99_ms").get<double>(), 8.0);
  EXPECT_DOUBLE_EQ(fusion.at("max_ms").get<double>(), 9.0);
  EXPECT_DOUBLE_EQ(fusion.at("queue_wait_p99_ms").get<double>(), 1.5);
  EXPECT_EQ(fusion.at("dropped"), 0);
  EXPECT_EQ(fusion.at("deadline_misses"), 0);
  EXPECT_DOUBLE_EQ(fusion.at("budget_ms").get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(fusion.at("cpu_s").get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(fusion.at("cpu_share").get<double>(), 0.05);
  const nlohmann::json& seg = j.at("stages").at("segmentation");
  EXPECT_EQ(seg.at("deadline_misses"), 2);
  EXPECT_TRUE(seg.at("cpu_s").is_null());  // unknown
  // Capture has no input queue: no queue wait samples, so null (never NaN or 0).
  EXPECT_TRUE(j.at("stages").at("capture").at("queue_wait_p99_ms").is_null());
}

TEST(ProfileReportTest, DropsAreReportedOnTheirStage) {
  ProfileInputs in = oracle_run();
  in.dropped = 7;
  in.completed = 1783;
  in.dropped_by_stage = {{"fusion", 5}, {"planning", 2}};
  const nlohmann::json j = profile_json(in);
  EXPECT_EQ(j.at("stages").at("fusion").at("dropped"), 5);
  EXPECT_EQ(j.at("stages").at("planning").at("dropped"), 2);
  EXPECT_EQ(j.at("stages").at("projection").at("dropped"), 0);
  EXPECT_EQ(j.at("frames").at("dropped"), 7);
  EXPECT_TRUE(j.at("frames").at("accounting_holds").get<bool>());
}

TEST(ProfileReportTest, EndToEndFramesAndBackend) {
  const nlohmann::json j = profile_json(oracle_run());
  const nlohmann::json& map = j.at("end_to_end").at("capture_to_map");
  EXPECT_EQ(map.at("count"), 1800);
  EXPECT_DOUBLE_EQ(map.at("p50_ms").get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(map.at("p95_ms").get<double>(), 40.0);
  EXPECT_DOUBLE_EQ(map.at("p99_ms").get<double>(), 45.0);
  EXPECT_DOUBLE_EQ(map.at("max_ms").get<double>(), 48.0);
  const nlohmann::json& plan = j.at("end_to_end").at("capture_to_plan");
  EXPECT_EQ(plan.at("count"), 0);
  for (const char* key : {"p50_ms", "p95_ms", "p99_ms", "max_ms"}) {
    EXPECT_TRUE(plan.at(key).is_null()) << key;
  }
  const nlohmann::json& frames = j.at("frames");
  EXPECT_EQ(frames.at("captured"), 1800);
  EXPECT_EQ(frames.at("completed"), 1790);
  EXPECT_EQ(frames.at("dropped"), 0);
  EXPECT_EQ(frames.at("rejected"), 4);
  EXPECT_EQ(frames.at("in_flight"), 6);
  EXPECT_DOUBLE_EQ(frames.at("rate_hz_requested").get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(frames.at("rate_hz_achieved").get<double>(), 29.8);
  EXPECT_TRUE(frames.at("accounting_holds").get<bool>());
  EXPECT_EQ(j.at("segmentation_backend"), "oracle");
  EXPECT_DOUBLE_EQ(j.at("duration_s").get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(j.at("latencies").at("map_lock_wait").at("p99_ms").get<double>(), 0.3);
  EXPECT_EQ(j.at("queues").at("capture_to_segmentation").at("max_depth"), 2);
  EXPECT_DOUBLE_EQ(j.at("thread_cpu_s").at("main").get<double>(), 0.5);
  EXPECT_TRUE(j.at("process_cpu_s").is_null());
}

TEST(ProfileReportTest, TheMachinesLoadIsReportedBesideTheLatencies) {
  ProfileInputs in = oracle_run();
  EXPECT_TRUE(profile_json(in).at("machine_load").is_null());
  EXPECT_NE(profile_markdown(in).find("Machine over the run: unknown (not measured)"),
            std::string::npos);
  in.machine_load_unknown_because = "/proc/stat: cannot be opened";
  EXPECT_NE(profile_markdown(in).find("unknown (/proc/stat: cannot be opened)"), std::string::npos);
  MachineLoad load;
  load.wall_s = 60.0;
  load.cpus = 2.0;
  load.steal_share = 0.25;
  load.busy_share = 0.6;
  load.own_share = 0.5;
  load.others_share = 0.1;
  load.idle_share = 0.15;
  in.machine_load = load;
  const nlohmann::json m = profile_json(in).at("machine_load");
  EXPECT_DOUBLE_EQ(m.at("steal_share").get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(m.at("others_share").get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(m.at("cpus").get<double>(), 2.0);
  EXPECT_NE(profile_markdown(in).find("Machine over the run: steal 25.0 %, other processes 10.0 %, "
                                      "this process 50.0 % of 2.0 CPUs over 60.0 s"),
            std::string::npos);
}

TEST(ProfileReportTest, BrokenAccountingIsFlagged) {
  ProfileInputs in = oracle_run();
  in.in_flight = 5;  // one frame unaccounted for
  EXPECT_FALSE(profile_json(in).at("frames").at("accounting_holds").get<bool>());
  EXPECT_NE(profile_markdown(in).find("DOES NOT HOLD"), std::string::npos);
}

TEST(ProfileReportTest, PaperComparisonSetsOursBesideThePapers) {
  const nlohmann::json p = profile_json(oracle_run()).at("paper");
  const nlohmann::json& mapping = p.at("mapping");
  EXPECT_DOUBLE_EQ(mapping.at("paper_ms").get<double>(), 170.2);
  EXPECT_DOUBLE_EQ(mapping.at("capture_to_map_p50_ms").get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(mapping.at("capture_to_map_p99_ms").get<double>(), 45.0);
  EXPECT_DOUBLE_EQ(mapping.at("service_p50_ms").get<double>(), 20.0 + 5.0 + 4.0);
  EXPECT_DOUBLE_EQ(mapping.at("service_p99_ms").get<double>(), 28.0 + 7.0 + 8.0);
  EXPECT_DOUBLE_EQ(mapping.at("capture_to_map_p50_over_paper").get<double>(), 30.0 / 170.2);
  EXPECT_DOUBLE_EQ(mapping.at("capture_to_map_p99_over_paper").get<double>(), 45.0 / 170.2);
  EXPECT_DOUBLE_EQ(mapping.at("service_p50_over_paper").get<double>(), 29.0 / 170.2);
  EXPECT_DOUBLE_EQ(mapping.at("service_p99_over_paper").get<double>(), 43.0 / 170.2);
  const nlohmann::json& planning = p.at("planning");
  EXPECT_DOUBLE_EQ(planning.at("paper_ms").get<double>(), 101.5);
  EXPECT_DOUBLE_EQ(planning.at("service_p50_ms").get<double>(), 12.0);
  EXPECT_DOUBLE_EQ(planning.at("service_p99_ms").get<double>(), 25.0);
  EXPECT_DOUBLE_EQ(planning.at("service_p50_over_paper").get<double>(), 12.0 / 101.5);
  EXPECT_DOUBLE_EQ(planning.at("service_p99_over_paper").get<double>(), 25.0 / 101.5);
}

TEST(ProfileReportTest, EmptyRunHasNullsNotNaN) {
  ProfileInputs in;
  in.segmentation_backend = "oracle";
  const nlohmann::json j = profile_json(in);
  EXPECT_TRUE(j.at("stages").at("fusion").at("p99_ms").is_null());
  EXPECT_TRUE(j.at("stages").at("fusion").at("cpu_share").is_null());
  EXPECT_TRUE(j.at("paper").at("mapping").at("service_p50_ms").is_null());
  EXPECT_TRUE(j.at("paper").at("planning").at("service_p99_over_paper").is_null());
  EXPECT_EQ(j.dump().find("NaN"), std::string::npos);
  // Nothing measured: the latency targets are not met.
  EXPECT_FALSE(target(j, "fusion service p99").at("met").get<bool>());
  EXPECT_EQ(target(j, "fusion service p99").at("measured"), "no samples");
  EXPECT_FALSE(target(j, "oracle: achieved capture rate").at("met").get<bool>());
}

TEST(ProfileReportTest, OracleRunMeetingEveryTarget) {
  const std::vector<TargetCheck> targets = profile_targets(oracle_run());
  ASSERT_EQ(targets.size(), 6u);
  for (const TargetCheck& t : targets) EXPECT_TRUE(t.met) << t.name << ": " << t.measured;
  EXPECT_EQ(targets[0].name, "oracle: run at the target's rate and duration");
  EXPECT_EQ(targets[3].name, "oracle: capture->map p99");
  EXPECT_EQ(targets[3].requirement, "<= 50 ms");
  EXPECT_EQ(targets[3].measured, "45.00 ms");
}

TEST(ProfileReportTest, EachOracleTargetFailsOnItsOwn) {
  {
    ProfileInputs in = oracle_run();
    in.dropped = 1;
    in.completed = 1789;
    const nlohmann::json j = profile_json(in);
    EXPECT_FALSE(target(j, "oracle: no dropped frames").at("met").get<bool>());
    EXPECT_EQ(target(j, "oracle: no dropped frames").at("measured"), "1 dropped");
    EXPECT_TRUE(target(j, "oracle: achieved capture rate").at("met").get<bool>());
  }
  {
    ProfileInputs in = oracle_run();
    in.rate_hz_achieved = 29.69;  // under 99 % of 30 Hz (29.7)
    EXPECT_FALSE(target(profile_json(in), "oracle: achieved capture rate").at("met").get<bool>());
    in.rate_hz_achieved = 29.7;  // exactly 99 %
    EXPECT_TRUE(target(profile_json(in), "oracle: achieved capture rate").at("met").get<bool>());
  }
  {
    ProfileInputs in = oracle_run();
    in.recorder.capture_to_map = summary(1800, 30, 40, 50.5, 60);
    EXPECT_FALSE(target(profile_json(in), "oracle: capture->map p99").at("met").get<bool>());
    in.recorder.capture_to_map = summary(1800, 30, 40, 50, 60);  // the limit itself is met
    EXPECT_TRUE(target(profile_json(in), "oracle: capture->map p99").at("met").get<bool>());
  }
  {
    ProfileInputs in = oracle_run();
    in.duration_s = 20.0;
    EXPECT_FALSE(target(profile_json(in), "oracle: run at the target's rate and duration")
                     .at("met")
                     .get<bool>());
  }
  {
    ProfileInputs in = oracle_run();
    stage(in, Stage::kFusion).service = summary(1800, 4, 6, 10.5, 12);
    stage(in, Stage::kPlanning).service = summary(40, 12, 20, 31, 40);
    const nlohmann::json j = profile_json(in);
    EXPECT_FALSE(target(j, "fusion service p99").at("met").get<bool>());
    EXPECT_FALSE(target(j, "planning service p99").at("met").get<bool>());
    EXPECT_TRUE(target(j, "oracle: capture->map p99").at("met").get<bool>());
  }
}

TEST(ProfileReportTest, NetworkTargetsApplyToTheOnnxBackend) {
  ProfileInputs in = oracle_run();
  in.segmentation_backend = "onnx";
  in.rate_hz_requested = 10.0;
  in.rate_hz_achieved = 9.0;  // no rate target for the network
  in.recorder.capture_to_map = summary(600, 60, 80, 90, 99);
  const std::vector<TargetCheck> targets = profile_targets(in);
  ASSERT_EQ(targets.size(), 5u);
  for (const TargetCheck& t : targets) {
    EXPECT_TRUE(t.met) << t.name;
    EXPECT_EQ(t.name.find("oracle"), std::string::npos) << t.name;
  }
  EXPECT_EQ(targets[2].name, "onnx: capture->map p99");
  EXPECT_EQ(targets[2].requirement, "<= 100 ms");
  in.recorder.capture_to_map = summary(600, 60, 80, 101, 120);
  EXPECT_FALSE(profile_targets(in)[2].met);
  in.rate_hz_requested = 30.0;  // not the network target's 10 Hz
  EXPECT_FALSE(profile_targets(in)[0].met);
}

TEST(ProfileReportTest, MarkdownMarksEachTargetMetOrNotMet) {
  ProfileInputs in = oracle_run();
  stage(in, Stage::kPlanning).service = summary(40, 12, 20, 31, 40);
  const std::string md = profile_markdown(in);
  EXPECT_NE(md.find("| fusion service p99 | <= 10 ms | 8.00 ms | met |"), std::string::npos) << md;
  EXPECT_NE(md.find("| planning service p99 | <= 30 ms | 31.00 ms | not met |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| oracle: capture->map p99 | <= 50 ms | 45.00 ms | met |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| oracle: no dropped frames | 0 dropped | 0 dropped | met |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| oracle: achieved capture rate | >= 99 % of the request | 29.80 of 30.00 "
                    "Hz | met |"),
            std::string::npos)
      << md;
  // The stage table, end to end, frames and the paper rows.
  EXPECT_NE(md.find("| fusion | 1800 | 4.00 | 6.00 | 8.00 | 9.00 | 10.00 | 0 | 1.50 | 0 | 3.00 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| capture | 1800 | 1.00 | 2.00 | 3.00 | 4.00 | 33.00 | 0 | - | 0 | - |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| capture->plan | 0 | - | - | - | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1800 | 1790 | 0 | 4 | 6 | 30.00 | 29.80 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| planning: planning service | 101.5 | 12.00 | 31.00 | 0.118 | 0.305 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| map_lock_wait | 40 | 0.10 | 0.20 | 0.30 | 0.40 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("nan"), std::string::npos);
}

TEST(ProfileReportTest, ExtraIsMergedAndChecked) {
  ProfileInputs in = oracle_run();
  in.extra = {{"map_lock", {{"readers", 3}}}, {"config", "pipeline.yaml"}};
  const nlohmann::json j = profile_json(in);
  EXPECT_EQ(j.at("map_lock").at("readers"), 3);
  EXPECT_EQ(j.at("config"), "pipeline.yaml");
  in.extra = {{"frames", 1}};
  EXPECT_THROW((void)profile_json(in), std::invalid_argument);
  in.extra = nlohmann::json::array({1, 2});
  EXPECT_THROW((void)profile_json(in), std::invalid_argument);
}

TEST(ProfileReportTest, RejectsDropsOnAnUnknownStage) {
  ProfileInputs in = oracle_run();
  in.dropped_by_stage = {{"fuison", 1}};
  EXPECT_THROW((void)profile_json(in), std::invalid_argument);
  EXPECT_THROW((void)profile_markdown(in), std::invalid_argument);
}

int count_colour(const cv::Mat& image, RgbColour c) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) n += image.at<cv::Vec3b>(y, x) == cv::Vec3b(c.b, c.g, c.r);
  }
  return n;
}

TEST(ProfileReportTest, WritesEveryPlotAsADecodablePngOfTheRightSize) {
  const test::TempDir dir;
  const auto out = dir.path() / "plots";  // created by the writer
  write_profile_plots(out, oracle_run());
  const std::vector<std::string> names = profile_plot_names();
  ASSERT_EQ(names.size(), static_cast<std::size_t>(kStageCount) + 2);
  EXPECT_EQ(names[3], "latency_fusion.png");
  for (const std::string& name : names) {
    const cv::Mat image = cv::imread((out / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(image.empty()) << name;
    EXPECT_EQ(image.cols, kProfilePlotWidth) << name;
    EXPECT_EQ(image.rows, kProfilePlotHeight) << name;
    EXPECT_EQ(image.type(), CV_8UC3) << name;
  }
  // Fusion has binned samples, drawn as bars; segmentation has none (only a summary).
  const cv::Mat fusion = cv::imread((out / "latency_fusion.png").string());
  const cv::Mat seg = cv::imread((out / "latency_segmentation.png").string());
  EXPECT_GT(count_colour(fusion, plot_palette(0)), 100);
  EXPECT_EQ(count_colour(seg, plot_palette(0)), 0);
}

TEST(ProfileReportTest, PlotsOfAnEmptyRunAreWrittenToo) {
  const test::TempDir dir;
  write_profile_plots(dir.path(), ProfileInputs{});
  for (const std::string& name : profile_plot_names()) {
    const cv::Mat image = cv::imread((dir.path() / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(image.empty()) << name;
    EXPECT_EQ(image.size(), cv::Size(kProfilePlotWidth, kProfilePlotHeight)) << name;
  }
}

}  // namespace
}  // namespace semex::profiling
