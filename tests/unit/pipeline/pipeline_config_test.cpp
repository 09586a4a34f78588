// PipelineConfig: defaults, reading the `pipeline` map and config/pipeline.yaml, and unknown
// keys, bad policy names and out-of-range values rejected with the file and key path.

#include "pipeline/pipeline_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "semex/core/config/config_document.hpp"
#include "semex/core/config/config_reader.hpp"
#include "unit/core/config_test_support.hpp"

namespace semex::pipeline {
namespace {

using semex::test::throws_config_error;

PipelineConfig load(const std::string& yaml) {
  return PipelineConfig::from_config(ConfigDocument::from_string(yaml, "pipeline.yaml").reader());
}

TEST(PipelineConfigTest, DefaultsAreValid) {
  const PipelineConfig c;
  EXPECT_NO_THROW(c.validate());
  for (const EdgeConfig& e : c.edges) {
    EXPECT_EQ(e.capacity, 4);
    EXPECT_EQ(e.policy, QueuePolicy::kBlock);
  }
  EXPECT_DOUBLE_EQ(c.stage(Stage::kCapture).budget_ms, 33.3);
  EXPECT_DOUBLE_EQ(c.stage(Stage::kSegmentation).budget_ms, 30.0);
  EXPECT_DOUBLE_EQ(c.stage(Stage::kProjection).budget_ms, 10.0);
  EXPECT_DOUBLE_EQ(c.stage(Stage::kFusion).budget_ms, 10.0);
  EXPECT_DOUBLE_EQ(c.stage(Stage::kPlanning).budget_ms, 30.0);
  EXPECT_EQ(c.stage(Stage::kSegmentation).tbb_threads, 2);
  EXPECT_EQ(c.stage(Stage::kProjection).tbb_threads, 2);
  EXPECT_EQ(c.stage(Stage::kFusion).tbb_threads, 2);
  EXPECT_EQ(c.stage(Stage::kPlanning).tbb_threads, 2);
  EXPECT_EQ(c.push_timeout_ms, 5);
  EXPECT_EQ(c.stop_timeout_ms, 1000);
}

TEST(PipelineConfigTest, MissingMapKeepsDefaults) {
  const PipelineConfig c = load("other: 1\n");
  EXPECT_EQ(c.edge(Edge::kFusionToPlanning).capacity, 4);
  EXPECT_DOUBLE_EQ(c.stage(Stage::kCapture).budget_ms, 33.3);
}

TEST(PipelineConfigTest, ReadsEveryKey) {
  const PipelineConfig c = load(
      "pipeline:\n"
      "  push_timeout_ms: 2\n"
      "  stop_timeout_ms: 250\n"
      "  edges:\n"
      "    capture_to_segmentation: {capacity: 1, policy: latest}\n"
      "    segmentation_to_projection: {capacity: 2, policy: drop_newest}\n"
      "    projection_to_fusion: {capacity: 3}\n"
      "    fusion_to_planning: {policy: latest}\n"
      "  stages:\n"
      "    capture: {budget_ms: 50}\n"
      "    segmentation: {budget_ms: 25.5, tbb_threads: 0}\n"
      "    projection: {budget_ms: 5}\n"
      "    fusion: {tbb_threads: 3}\n"
      "    planning: {budget_ms: 100, tbb_threads: 1}\n");
  EXPECT_EQ(c.push_timeout_ms, 2);
  EXPECT_EQ(c.stop_timeout_ms, 250);
  EXPECT_EQ(c.edge(Edge::kCaptureToSegmentation).capacity, 1);
  EXPECT_EQ(c.edge(Edge::kCaptureToSegmentation).policy, QueuePolicy::kLatest);
  EXPECT_EQ(c.edge(Edge::kSegmentationToProjection).capacity, 2);
  EXPECT_EQ(c.edge(Edge::kSegmentationToProjection).policy, QueuePolicy::kDropNewest);
  EXPECT_EQ(c.edge(Edge::kProjectionToFusion).capacity, 3);
  EXPECT_EQ(c.edge(Edge::kProjectionToFusion).policy, QueuePolicy::kBlock);
  EXPECT_EQ(c.edge(Edge::kFusionToPlanning).capacity, 4);
  EXPECT_EQ(c.edge(Edge::kFusionToPlanning).policy, QueuePolicy::kLatest);
  EXPECT_DOUBLE_EQ(c.stage(Stage::kCapture).budget_ms, 50.0);
  EXPECT_DOUBLE_EQ(c.stage(Stage::kSegmentation).budget_ms, 25.5);
  EXPECT_EQ(c.stage(Stage::kSegmentation).tbb_threads, 0);
  EXPECT_DOUBLE_EQ(c.stage(Stage::kProjection).budget_ms, 5.0);
  EXPECT_DOUBLE_EQ(c.stage(Stage::kFusion).budget_ms, 10.0);
  EXPECT_EQ(c.stage(Stage::kFusion).tbb_threads, 3);
  EXPECT_DOUBLE_EQ(c.stage(Stage::kPlanning).budget_ms, 100.0);
  EXPECT_EQ(c.stage(Stage::kPlanning).tbb_threads, 1);
}

TEST(PipelineConfigTest, ShippedFileHoldsTheDefaults) {
  const PipelineConfig c = PipelineConfig::from_config(
      ConfigDocument::load(SEMEX_SOURCE_DIR "/config/pipeline.yaml").reader());
  const PipelineConfig d;
  for (int i = 0; i < kEdgeCount; ++i) {
    EXPECT_EQ(c.edges[i].capacity, d.edges[i].capacity);
    EXPECT_EQ(c.edges[i].policy, d.edges[i].policy);
  }
  for (int i = 0; i < kStageCount; ++i) {
    EXPECT_DOUBLE_EQ(c.stages[i].budget_ms, d.stages[i].budget_ms);
    EXPECT_EQ(c.stages[i].tbb_threads, d.stages[i].tbb_threads);
  }
  EXPECT_EQ(c.push_timeout_ms, d.push_timeout_ms);
  EXPECT_EQ(c.stop_timeout_ms, d.stop_timeout_ms);
}

TEST(PipelineConfigTest, DurationsAndQueueOptions) {
  const PipelineConfig c;
  EXPECT_EQ(c.budget(Stage::kCapture), std::chrono::nanoseconds(33'300'000));
  EXPECT_EQ(c.budget(Stage::kProjection), std::chrono::milliseconds(10));
  EXPECT_EQ(c.push_timeout(), std::chrono::milliseconds(5));
  EXPECT_EQ(c.stop_timeout(), std::chrono::seconds(1));
  const FrameQueueOptions o = load(
                                  "pipeline:\n  edges:\n    projection_to_fusion: {capacity: 7, "
                                  "policy: drop_newest}\n")
                                  .queue_options(Edge::kProjectionToFusion);
  EXPECT_EQ(o.name, "projection_to_fusion");
  EXPECT_EQ(o.capacity, 7u);
  EXPECT_EQ(o.policy, QueuePolicy::kDropNewest);
  EXPECT_EQ(o.wait_slice, std::chrono::milliseconds(5));
  EXPECT_EQ(edge_name(Edge::kCaptureToSegmentation), "capture_to_segmentation");
  EXPECT_EQ(edge_name(Edge::kFusionToPlanning), "fusion_to_planning");
}

TEST(PipelineConfigTest, BadPolicyNamesTheKeyAndTheAcceptedValues) {
  EXPECT_TRUE(throws_config_error(
      [] { (void)load("pipeline:\n  edges:\n    fusion_to_planning: {policy: newest}\n"); },
      {"pipeline.yaml", "pipeline.edges.fusion_to_planning.policy", "block, drop_newest or latest",
       "'newest'"}));
}

TEST(PipelineConfigTest, OutOfRangeValuesNameTheKey) {
  EXPECT_TRUE(throws_config_error(
      [] { (void)load("pipeline:\n  edges:\n    capture_to_segmentation: {capacity: 0}\n"); },
      {"pipeline.yaml", "pipeline.edges.capture_to_segmentation.capacity", "[1, 1024]"}));
  EXPECT_TRUE(throws_config_error(
      [] { (void)load("pipeline:\n  stages:\n    projection: {budget_ms: 0}\n"); },
      {"pipeline.yaml", "pipeline.stages.projection.budget_ms"}));
  EXPECT_TRUE(throws_config_error(
      [] { (void)load("pipeline:\n  stages:\n    capture: {budget_ms: -1}\n"); },
      {"pipeline.stages.capture.budget_ms"}));
  EXPECT_TRUE(throws_config_error(
      [] { (void)load("pipeline:\n  stages:\n    fusion: {tbb_threads: -1}\n"); },
      {"pipeline.yaml", "pipeline.stages.fusion.tbb_threads"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("pipeline:\n  push_timeout_ms: 0\n"); },
                                  {"pipeline.yaml", "pipeline.push_timeout_ms"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("pipeline:\n  stop_timeout_ms: 0\n"); },
                                  {"pipeline.yaml", "pipeline.stop_timeout_ms"}));
}

TEST(PipelineConfigTest, RejectsUnknownKeysAndWrongTypes) {
  EXPECT_TRUE(throws_config_error([] { (void)load("pipeline:\n  queue_size: 3\n"); },
                                  {"pipeline.yaml", "pipeline.queue_size", "unknown key"}));
  EXPECT_TRUE(throws_config_error(
      [] { (void)load("pipeline:\n  edges:\n    capture_to_fusion: {capacity: 3}\n"); },
      {"pipeline.yaml", "pipeline.edges.capture_to_fusion", "unknown key"}));
  EXPECT_TRUE(throws_config_error(
      [] { (void)load("pipeline:\n  edges:\n    projection_to_fusion: {size: 3}\n"); },
      {"pipeline.yaml", "pipeline.edges.projection_to_fusion.size", "unknown key"}));
  // Capture runs no oneTBB loops, so it has no arena to size.
  EXPECT_TRUE(throws_config_error(
      [] { (void)load("pipeline:\n  stages:\n    capture: {tbb_threads: 2}\n"); },
      {"pipeline.yaml", "pipeline.stages.capture.tbb_threads", "unknown key"}));
  EXPECT_TRUE(
      throws_config_error([] { (void)load("pipeline:\n  stages:\n    mapping: {budget_ms: 3}\n"); },
                          {"pipeline.yaml", "pipeline.stages.mapping", "unknown key"}));
  EXPECT_TRUE(throws_config_error(
      [] { (void)load("pipeline:\n  edges:\n    capture_to_segmentation: {capacity: two}\n"); },
      {"pipeline.yaml", "pipeline.edges.capture_to_segmentation.capacity"}));
}

TEST(PipelineConfigTest, OverridesWithSetNameTheirOrigin) {
  ConfigDocument doc = ConfigDocument::from_string("pipeline:\n  push_timeout_ms: 5\n", "p.yaml");
  doc.set("pipeline.edges.fusion_to_planning.capacity=0");
  EXPECT_TRUE(throws_config_error([&] { (void)PipelineConfig::from_config(doc.reader()); },
                                  {"--set pipeline.edges.fusion_to_planning.capacity"}));
}

}  // namespace
}  // namespace semex::pipeline
