// The staged mapping pipeline on a short rendered sequence of the default shipyard (small
// camera, oracle segmentation): the threaded run builds the same map as the sequential one,
// and every frame is accounted for when queues drop, when the run is stopped with full
// queues, and when stages reject bad frames. Stages are stalled with latches in the test
// hooks, never with sleeps.

#include "pipeline/staged_pipeline.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <latch>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "pipeline/app_config.hpp"
#include "semex/io/tum_sequence_writer.hpp"
#include "semex/sim/depth_noise.hpp"
#include "semex/sim/renderer.hpp"
#include "support/temp_dir.hpp"

namespace semex::pipeline {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 20;

PipelineConfig all_edges(int capacity, QueuePolicy policy = QueuePolicy::kBlock) {
  PipelineConfig c;
  for (EdgeConfig& e : c.edges) e = {capacity, policy};
  c.push_timeout_ms = 2;
  c.stop_timeout_ms = 2000;
  return c;
}

std::unique_ptr<Frame> clone(const Frame& f) {
  auto c = std::make_unique<Frame>();
  c->id = f.id;
  c->stamp = f.stamp;
  c->T_W_C = f.T_W_C;
  c->bgr = f.bgr.clone();
  c->depth = f.depth.clone();
  c->labels = f.labels.clone();
  return c;
}

// Every node (inner and leaf) of both trees, in the same depth-first order: same keys,
// depths, occupancy log-odds and class log-probabilities, bit for bit.
void expect_same_map(const SemanticOcTree& a, const SemanticOcTree& b) {
  ASSERT_EQ(a.size(), b.size());
  const int k = a.num_classes();
  ASSERT_EQ(k, b.num_classes());
  auto ia = a.begin_tree();
  auto ib = b.begin_tree();
  std::size_t nodes = 0;
  for (; ia != a.end_tree() && ib != b.end_tree(); ++ia, ++ib, ++nodes) {
    ASSERT_EQ(ia.getKey(), ib.getKey()) << "node " << nodes;
    ASSERT_EQ(ia.getDepth(), ib.getDepth()) << "node " << nodes;
    ASSERT_EQ(ia->getLogOdds(), ib->getLogOdds()) << "node " << nodes;
    for (int c = 0; c < k; ++c) {
      ASSERT_EQ(ia->log_probabilities()[c], ib->log_probabilities()[c])
          << "node " << nodes << " class " << c;
    }
    ASSERT_TRUE(*ia == *ib) << "node " << nodes;
  }
  EXPECT_TRUE(ia == a.end_tree() && ib == b.end_tree());
  EXPECT_EQ(nodes, a.size());
}

void expect_balanced(const PipelineResult& r) {
  EXPECT_TRUE(r.check.balanced) << r.check.description;
  EXPECT_EQ(r.counts.accounted(), r.counts.captured) << r.check.description;
}

class StagedPipelineTest : public ::testing::Test {
 protected:
  // One recording for the whole suite: rendering is the slow part.
  static void SetUpTestSuite() {
    config_ = std::make_unique<app::AppConfig>(app::load_app_config(
        app::default_config_path(),
        {"camera.width=128", "camera.height=72", "segmentation.backend=oracle"}));
    dir_ = std::make_unique<test::TempDir>();
    const Renderer renderer(config_->scene, config_->camera, config_->sky_class);
    {
      TumSequenceWriter writer(sequence(), renderer.camera());
      for (int i = 0; i < kFrames; ++i) {
        // Along the hull's south side, turning slowly towards it.
        Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
        T_W_B.translation() = Eigen::Vector3d(30.0, 4.0 + 0.2 * i, 3.0);
        T_W_B.linear() =
            Eigen::AngleAxisd((90.0 + 3.0 * i) * M_PI / 180.0, Eigen::Vector3d::UnitZ())
                .toRotationMatrix();
        Frame f;
        f.id = static_cast<std::uint64_t>(i);
        f.stamp = 0.1 * i;
        renderer.render_frame(T_W_B, frame_noise_seed(1, f.id), f);
        writer.write(f);
      }
      writer.close();
    }
    ReplaySource source(sequence());
    camera_ = std::make_unique<PinholeCamera>(source.camera());
    frames_ = std::make_unique<std::vector<std::unique_ptr<Frame>>>();
    while (auto f = source.next()) {
      f->stamps = {};
      frames_->push_back(std::move(f));
    }
  }
  static void TearDownTestSuite() {
    frames_.reset();
    camera_.reset();
    dir_.reset();
    config_.reset();
  }

  static fs::path sequence() { return dir_->path() / "seq"; }

  static MappingComponents components() {
    const MappingChainConfig chain{config_->classes, config_->segmentation, config_->projection,
                                   config_->mapping, 1};
    return MappingComponents::make(chain, *camera_);
  }

  // Copies of the first n recorded frames; `edit` may spoil some.
  static GeneratorSource frames(std::size_t n, std::function<void(Frame&)> edit = {},
                                std::function<void(std::size_t)> on_call = {}) {
    auto index = std::make_shared<std::size_t>(0);
    return GeneratorSource(
        *camera_,
        [index, n, edit, on_call]() -> std::unique_ptr<Frame> {
          const std::size_t i = (*index)++;
          if (on_call) on_call(i);
          if (i >= n) return nullptr;
          auto f = clone(*(*frames_)[i]);
          if (edit) edit(*f);
          return f;
        },
        n);
  }

  // A threaded run on queues of capacity 1 whose fusion stage holds frame 0 until
  // release_fusion: frames 1..5 fill the three queues and the two middle stages, and the
  // source is asked for frame 6 only once frame 5 is queued, so capture's push of frame 6
  // blocks. Constructed, it returns once capture is blocked; join the runner after a stop.
  struct BlockedRun {
    explicit BlockedRun(const PipelineConfig& config)
        : pipeline(config, components(), fusion_holds_frame_0()),
          source(frames(kFrames, {},
                        [this](std::size_t i) {
                          if (i == 6) capture_blocked.count_down();
                        })),
          runner([this] { result = pipeline.run(source); }) {
      capture_blocked.wait();
    }
    PipelineHooks fusion_holds_frame_0() {
      PipelineHooks hooks;
      hooks.before_stage[static_cast<int>(Stage::kFusion)] = [this](const Frame& f) {
        if (f.id == 0) release_fusion.wait();
      };
      return hooks;
    }

    std::latch release_fusion{1};
    std::latch capture_blocked{1};
    StagedPipeline pipeline;
    GeneratorSource source;
    std::optional<PipelineResult> result;
    std::thread runner;
  };

  static inline std::unique_ptr<app::AppConfig> config_;
  static inline std::unique_ptr<test::TempDir> dir_;
  static inline std::unique_ptr<PinholeCamera> camera_;
  static inline std::unique_ptr<std::vector<std::unique_ptr<Frame>>> frames_;
};

TEST_F(StagedPipelineTest, ThreadedRunBuildsTheSameMapAsTheSequentialRun) {
  ASSERT_EQ(frames_->size(), static_cast<std::size_t>(kFrames));
  ReplayOptions options;
  options.require_labels = true;

  StagedPipeline sequential(all_edges(4), components());
  ReplaySource seq_source(sequence(), options);
  const PipelineResult rs = sequential.run_sequential(seq_source);

  // Capacity 1: the stages run in lock step with backpressure on every edge.
  StagedPipeline threaded(all_edges(1), components());
  ReplaySource thr_source(sequence(), options);
  const PipelineResult rt = threaded.run(thr_source);

  for (const PipelineResult* r : {&rs, &rt}) {
    expect_balanced(*r);
    EXPECT_EQ(r->counts.captured, static_cast<std::uint64_t>(kFrames));
    EXPECT_EQ(r->counts.completed, static_cast<std::uint64_t>(kFrames));
    EXPECT_EQ(r->counts.dropped_total(), 0u);
    EXPECT_EQ(r->counts.rejected_total(), 0u);
    EXPECT_EQ(r->counts.in_flight_at_stop, 0u);
    EXPECT_FALSE(r->stopped);
  }
  EXPECT_FALSE(rs.threaded);
  EXPECT_TRUE(rt.threaded);
  ASSERT_EQ(rt.queues.size(), 3u);
  for (const QueueStats& q : rt.queues) {
    EXPECT_EQ(q.pushed, static_cast<std::uint64_t>(kFrames)) << q.name;
    EXPECT_EQ(q.popped, static_cast<std::uint64_t>(kFrames)) << q.name;
  }

  sequential.map().read([&](const SemanticOcTree& a) {
    EXPECT_GT(a.size(), 1000u);  // a real map, not two empty trees
    threaded.map().read([&](const SemanticOcTree& b) { expect_same_map(a, b); });
  });

  // Every stage of every frame is recorded, in the recorder and in the trace.
  const profiling::RecorderReport report = threaded.recorder().report();
  for (const Stage s :
       {Stage::kCapture, Stage::kSegmentation, Stage::kProjection, Stage::kFusion}) {
    EXPECT_EQ(report.stages[static_cast<int>(s)].service.count,
              static_cast<std::uint64_t>(kFrames));
  }
  EXPECT_EQ(report.capture_to_map.count, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(report.stages[static_cast<int>(Stage::kFusion)].queue_wait.count,
            static_cast<std::uint64_t>(kFrames));
  EXPECT_GE(threaded.trace().event_count(), static_cast<std::size_t>(4 * kFrames));
  EXPECT_EQ(threaded.map().lock_report().write_hold.count, static_cast<std::uint64_t>(kFrames));
  EXPECT_TRUE(threaded.report(rt).contains("latency"));
}

TEST_F(StagedPipelineTest, DropNewestCountsDropsOnTheEdgeOfAStalledFusion) {
  constexpr std::size_t kN = 10;
  PipelineConfig config = all_edges(4);
  config.edges[static_cast<int>(Edge::kProjectionToFusion)] = {1, QueuePolicy::kDropNewest};

  std::latch fusion_has_first(1);
  std::latch release_fusion(1);
  PipelineHooks hooks;
  hooks.before_stage[static_cast<int>(Stage::kFusion)] = [&](const Frame& f) {
    if (f.id == 0) {
      fusion_has_first.count_down();
      release_fusion.wait();
    }
  };
  // Frame 1 is projected only once fusion holds frame 0, so it finds the queue empty and
  // waits there; every later frame finds it full.
  hooks.before_stage[static_cast<int>(Stage::kProjection)] = [&](const Frame& f) {
    if (f.id == 1) fusion_has_first.wait();
  };
  hooks.after_stage[static_cast<int>(Stage::kProjection)] = [&](std::uint64_t id,
                                                                FrameOutcome outcome) {
    if (id >= 2) {
      EXPECT_EQ(outcome, FrameOutcome::kDropped) << "frame " << id;
    }
    if (id == kN - 1) release_fusion.count_down();
  };
  StagedPipeline pipeline(config, components(), hooks);
  GeneratorSource source = frames(kN);
  const PipelineResult r = pipeline.run(source);

  expect_balanced(r);
  EXPECT_EQ(r.counts.captured, kN);
  EXPECT_EQ(r.counts.completed, 2u);
  const FrameCounts::DropMap expected = {{{"projection_to_fusion", "full"}, kN - 2}};
  EXPECT_EQ(r.counts.dropped, expected);
  EXPECT_EQ(r.counts.in_flight_at_stop, 0u);
  ASSERT_EQ(r.queues.size(), 3u);
  EXPECT_EQ(r.queues[2].dropped_full, kN - 2);
  EXPECT_EQ(r.queues[0].dropped(), 0u);
}

TEST_F(StagedPipelineTest, StopWithFullBlockingQueuesEndsWithinTheStopTimeout) {
  PipelineConfig config = all_edges(1);
  config.stop_timeout_ms = 1000;

  BlockedRun run(config);

  const auto t0 = std::chrono::steady_clock::now();
  run.pipeline.request_stop();
  run.release_fusion.count_down();  // the stalled stage returns; it must not fuse after the stop
  run.runner.join();
  const auto elapsed = std::chrono::steady_clock::now() - t0;

  ASSERT_TRUE(run.result.has_value());
  const PipelineResult& r = *run.result;
  EXPECT_LT(elapsed, config.stop_timeout());
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.stop_timed_out);
  EXPECT_LT(r.stop_latency, config.stop_timeout());
  expect_balanced(r);
  EXPECT_EQ(r.counts.captured, 7u);
  EXPECT_EQ(r.counts.completed, 0u);
  EXPECT_EQ(r.counts.dropped_total(), 0u);
  EXPECT_EQ(r.counts.rejected_total(), 0u);
  EXPECT_EQ(r.counts.in_flight_at_stop, 7u);
  run.pipeline.map().read([](const SemanticOcTree& t) { EXPECT_EQ(t.size(), 0u); });
}

TEST_F(StagedPipelineTest, RejectedFramesAreCountedByReasonAndTheRunGoesOn) {
  constexpr std::size_t kN = 10;
  const auto spoil = [](Frame& f) {
    if (f.id == 2) {
      // A frame of another camera: consistent in itself (the oracle segments it), but not
      // of the calibrated size.
      for (cv::Mat* m : {&f.bgr, &f.depth, &f.labels}) {
        cv::resize(*m, *m, cv::Size(m->cols / 2, m->rows / 2), 0, 0, cv::INTER_NEAREST);
      }
    }
    if (f.id == 4) f.T_W_C.translation().x() = std::numeric_limits<double>::quiet_NaN();
    if (f.id == 6) f.labels = cv::Mat();  // the oracle has nothing to segment
  };
  const FrameCounts::RejectMap expected = {
      // The capture stage admits frames (FrameValidator): these two stop there.
      {{"capture", std::string(kRejectWrongSize)}, 1},
      {{"capture", std::string(kRejectBadPose)}, 1},
      {{"segmentation", std::string(to_string(SegmentationReject::kNoLabels))}, 1}};

  StagedPipeline threaded(all_edges(2), components());
  GeneratorSource thr_source = frames(kN, spoil);
  const PipelineResult rt = threaded.run(thr_source);
  StagedPipeline sequential(all_edges(2), components());
  GeneratorSource seq_source = frames(kN, spoil);
  const PipelineResult rs = sequential.run_sequential(seq_source);

  for (const PipelineResult* r : {&rt, &rs}) {
    expect_balanced(*r);
    EXPECT_EQ(r->counts.captured, kN);
    EXPECT_EQ(r->counts.completed, kN - 3);
    EXPECT_EQ(r->counts.rejected, expected);
    EXPECT_EQ(r->counts.dropped_total(), 0u);
    EXPECT_FALSE(r->stopped);
  }
  sequential.map().read([&](const SemanticOcTree& a) {
    threaded.map().read([&](const SemanticOcTree& b) { expect_same_map(a, b); });
  });
}

// The pose estimate relocalises at frame 8: from there every pose is 30 m further along y.
// With relocalise_after_frames 3, frames 8 and 9 are rejected as jumps and frame 10, the
// third of the new track, is accepted and the run maps the rest.
TEST_F(StagedPipelineTest, ARelocalisedTrackIsTakenUpAfterTheConfiguredFrames) {
  constexpr std::size_t kN = 14;
  const auto relocalise = [](Frame& f) {
    if (f.id >= 8) f.T_W_C.translation().y() += 30.0;
  };
  PipelineConfig config = all_edges(2);
  config.capture_checks.relocalise_after_frames = 3;
  const FrameCounts::RejectMap expected = {{{"capture", std::string(kRejectPoseJump)}, 2}};

  StagedPipeline threaded(config, components());
  GeneratorSource thr_source = frames(kN, relocalise);
  const PipelineResult rt = threaded.run(thr_source);
  StagedPipeline sequential(config, components());
  GeneratorSource seq_source = frames(kN, relocalise);
  const PipelineResult rs = sequential.run_sequential(seq_source);

  for (const PipelineResult* r : {&rt, &rs}) {
    expect_balanced(*r);
    EXPECT_EQ(r->counts.completed, kN - 2);
    EXPECT_EQ(r->counts.rejected, expected);
    EXPECT_EQ(r->relocalisations, 1u);
    EXPECT_EQ(r->to_json()["relocalisations"], 1);
  }
  sequential.map().read([&](const SemanticOcTree& a) {
    threaded.map().read([&](const SemanticOcTree& b) { expect_same_map(a, b); });
  });
}

// A segmenter whose own machinery fails on frame 3 (as a network runtime might).
class FailingSegmenter final : public Segmenter {
 public:
  explicit FailingSegmenter(std::unique_ptr<Segmenter> inner) : inner_(std::move(inner)) {}
  SegmentationResult segment(Frame& frame) override {
    if (frame.id == 3) throw std::runtime_error("inference failed");
    return inner_->segment(frame);
  }
  int num_classes() const override { return inner_->num_classes(); }
  std::string_view name() const override { return "failing"; }

 private:
  std::unique_ptr<Segmenter> inner_;
};

// A stage that outlives stop_timeout after a stop: the run reports stop_timed_out, still
// joins every thread (they use the pipeline) and accounts for every frame; the stalled frame
// is not fused after the stop.
TEST_F(StagedPipelineTest, AStageOverrunningTheStopTimeoutIsReportedAndStillJoined) {
  PipelineConfig config = all_edges(1);
  config.stop_timeout_ms = 50;

  BlockedRun run(config);

  run.pipeline.request_stop();
  // Held six times stop_timeout past the stop: an overrun on any machine.
  std::this_thread::sleep_for(6 * config.stop_timeout());
  run.release_fusion.count_down();
  run.runner.join();

  ASSERT_TRUE(run.result.has_value());
  const PipelineResult& r = *run.result;
  EXPECT_TRUE(r.stopped);
  EXPECT_TRUE(r.stop_timed_out);
  EXPECT_GE(r.stop_latency, config.stop_timeout());
  expect_balanced(r);
  EXPECT_EQ(r.counts.completed, 0u);
  EXPECT_EQ(r.counts.in_flight_at_stop, r.counts.captured);
  run.pipeline.map().read([](const SemanticOcTree& t) { EXPECT_EQ(t.size(), 0u); });
}

TEST_F(StagedPipelineTest, AStageThatThrowsStopsTheRunAndTheErrorComesUp) {
  for (const bool threaded : {true, false}) {
    MappingComponents c = components();
    c.segmenter = std::make_unique<FailingSegmenter>(std::move(c.segmenter));
    StagedPipeline pipeline(all_edges(2), std::move(c));
    GeneratorSource source = frames(kFrames);
    try {
      (void)(threaded ? pipeline.run(source) : pipeline.run_sequential(source));
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "inference failed");
    }
    const AccountingCheck check = pipeline.accounting().check();
    EXPECT_TRUE(check.balanced) << check.description;
    const FrameCounts counts = pipeline.accounting().counts();
    const FrameCounts::RejectMap expected = {{{"segmentation", "exception"}, 1}};
    EXPECT_EQ(counts.rejected, expected) << (threaded ? "threaded" : "sequential");
    EXPECT_TRUE(pipeline.stop_requested());
  }
}

}  // namespace
}  // namespace semex::pipeline
