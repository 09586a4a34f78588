#include "pipeline/pipeline_config.hpp"

#include <cmath>
#include <string>

#include "profiling/recorder/stage_names.hpp"
#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"

namespace semex::pipeline {
namespace {

constexpr std::array<std::string_view, kEdgeCount> kEdgeNames = {
    "capture_to_segmentation", "segmentation_to_projection", "projection_to_fusion",
    "fusion_to_planning"};

std::chrono::nanoseconds from_ms(double ms) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(ms * 1e6)));
}

}  // namespace

std::string_view to_string(CapturePacing pacing) {
  return pacing == CapturePacing::kFast ? "fast" : "real_time";
}

std::optional<CapturePacing> capture_pacing_from_string(std::string_view name) {
  if (name == "real_time") return CapturePacing::kRealTime;
  if (name == "fast") return CapturePacing::kFast;
  return std::nullopt;
}

std::string_view edge_name(Edge edge) { return kEdgeNames[static_cast<std::size_t>(edge)]; }

bool stage_uses_tbb(Stage stage) {
  return stage == Stage::kSegmentation || stage == Stage::kProjection || stage == Stage::kFusion ||
         stage == Stage::kPlanning;
}

std::chrono::nanoseconds PipelineConfig::budget(Stage s) const {
  return from_ms(stage(s).budget_ms);
}

std::chrono::nanoseconds PipelineConfig::push_timeout() const {
  return std::chrono::milliseconds(push_timeout_ms);
}

std::chrono::nanoseconds PipelineConfig::stop_timeout() const {
  return std::chrono::milliseconds(stop_timeout_ms);
}

FrameQueueOptions PipelineConfig::queue_options(Edge e) const {
  FrameQueueOptions o;
  o.name = std::string(edge_name(e));
  o.capacity = static_cast<std::size_t>(edge(e).capacity);
  o.policy = edge(e).policy;
  o.wait_slice = push_timeout();
  return o;
}

void PipelineConfig::validate() const {
  for (int i = 0; i < kEdgeCount; ++i) {
    const std::string key = "edges." + std::string(kEdgeNames[i]) + ".capacity";
    // 1024 frames of 640x480 RGB-D are ~2 GB: beyond that a queue only hides a stalled stage.
    check_field(edges[i].capacity >= 1 && edges[i].capacity <= 1024, key.c_str(),
                "must be in [1, 1024]");
  }
  for (int i = 0; i < kStageCount; ++i) {
    const auto stage = static_cast<Stage>(i);
    const std::string prefix = "stages." + std::string(profiling::stage_name(stage)) + ".";
    const double b = stages[i].budget_ms;
    check_field(std::isfinite(b) && b > 0.0 && b <= 60000.0, (prefix + "budget_ms").c_str(),
                "must be in (0, 60000] milliseconds");
    const int t = stages[i].tbb_threads;
    if (stage_uses_tbb(stage)) {
      check_field(t >= 0 && t <= 256, (prefix + "tbb_threads").c_str(),
                  "must be in [0, 256] (0 = oneTBB's default)");
    } else {
      check_field(t == 0, (prefix + "tbb_threads").c_str(), "this stage does not use oneTBB");
    }
  }
  check_field(push_timeout_ms >= 1 && push_timeout_ms <= 1000, "push_timeout_ms",
              "must be in [1, 1000] milliseconds");
  check_field(stop_timeout_ms >= 1 && stop_timeout_ms <= 600000, "stop_timeout_ms",
              "must be in [1, 600000] milliseconds");
  capture_checks.validate();
  check_field(std::isfinite(replan_lead_s) && replan_lead_s >= 0.0 && replan_lead_s <= 30.0,
              "replan_lead_s", "must be in [0, 30] seconds");
}

PipelineConfig PipelineConfig::from_config(const ConfigReader& root) {
  PipelineConfig c;
  ConfigReader r = root.child("pipeline");
  r.get("push_timeout_ms", c.push_timeout_ms).get("stop_timeout_ms", c.stop_timeout_ms);
  std::string pacing(to_string(c.pacing));
  r.get("pacing", pacing).get("replan_lead_s", c.replan_lead_s);
  const auto parsed_pacing = capture_pacing_from_string(pacing);
  if (!parsed_pacing) r.fail("pacing", "must be real_time or fast, got '" + pacing + "'");
  c.pacing = *parsed_pacing;
  ConfigReader checks = r.child("capture_checks");
  checks.get("max_speed_mps", c.capture_checks.max_speed_mps)
      .get("max_yaw_rate_deg_s", c.capture_checks.max_yaw_rate_deg_s)
      .get("relocalise_after_frames", c.capture_checks.relocalise_after_frames);
  checks.finish();

  ConfigReader edges = r.child("edges");
  for (int i = 0; i < kEdgeCount; ++i) {
    ConfigReader e = edges.child(kEdgeNames[i]);
    std::string policy(to_string(c.edges[i].policy));
    e.get("capacity", c.edges[i].capacity).get("policy", policy);
    const auto parsed = queue_policy_from_string(policy);
    if (!parsed) {
      e.fail("policy", "must be " + std::string(queue_policy_names()) + ", got '" + policy + "'");
    }
    c.edges[i].policy = *parsed;
    e.finish();
  }
  edges.finish();

  ConfigReader stages = r.child("stages");
  for (int i = 0; i < kStageCount; ++i) {
    const auto stage = static_cast<Stage>(i);
    ConfigReader s = stages.child(profiling::stage_name(stage));
    s.get("budget_ms", c.stages[i].budget_ms);
    if (stage_uses_tbb(stage)) s.get("tbb_threads", c.stages[i].tbb_threads);
    s.finish();
  }
  stages.finish();

  r.finish();
  r.validate(c);
  return c;
}

}  // namespace semex::pipeline
