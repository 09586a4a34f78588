#include "pipeline/simulation/threaded_mission.hpp"

#include <cmath>
#include <utility>

#include "semex/core/errors.hpp"

namespace semex::pipeline {
namespace {

MappingComponents mapping_components(const MissionConfig& c, const PinholeCamera& camera,
                                     std::uint64_t seed) {
  MappingChainConfig chain;
  chain.classes = c.classes;
  chain.segmentation = c.segmentation;
  chain.projection = c.projection;
  chain.mapping = c.mapping;
  chain.seed = seed;
  return MappingComponents::make(chain, camera);
}

double checked_rate(const ThreadedMissionOptions& o, const MissionConfig& c) {
  const double rate = o.rate_hz > 0.0 ? o.rate_hz : c.camera.rate_hz;
  check_field(std::isfinite(rate) && rate > 0.0 && rate <= 1000.0, "rate_hz",
              "must be in (0, 1000] frames per second");
  return rate;
}

}  // namespace

ThreadedMission::ThreadedMission(MissionConfig config, PipelineConfig pipeline, std::uint64_t seed,
                                 ThreadedMissionOptions options)
    : config_(std::move(config)),
      rate_hz_(checked_rate(options, config_)),
      renderer_(config_.scene, config_.camera, config_.sky_class),
      ground_truth_(load_mission_ground_truth(config_)) {
  pipeline.validate();
  flight_ = std::make_unique<FlightController>(config_.vehicle, mission_start_pose(config_.planner),
                                               rate_hz_);
  auto camera =
      std::make_unique<SimulatedCameraSource>(renderer_, *flight_, pipeline.pacing, rate_hz_, seed);
  camera_raw_ = camera.get();
  source_ = options.wrap_source ? options.wrap_source(std::move(camera)) : std::move(camera);
  if (!source_) throw Error("threaded mission: wrap_source returned no source");
  MappingComponents components = mapping_components(config_, renderer_.camera(), seed);
  if (options.wrap_segmenter) {
    components.segmenter = options.wrap_segmenter(std::move(components.segmenter));
  }
  ClosedLoopOptions loop;
  loop.iterations = options.iterations;
  loop.duration_s = options.duration_s;
  loop.measure_each = options.measure_each;
  loop.hooks = std::move(options.hooks);
  loop.before_plan = std::move(options.before_plan);
  loop.measure = [this](const SemanticOcTree& tree, IterationRecord& r) {
    measure_map(tree, config_, ground_truth_, r);
  };
  loop_ = std::make_unique<ClosedLoop>(closed_loop_config(config_), std::move(pipeline),
                                       std::move(components), *source_, *flight_, seed,
                                       std::move(loop));
}

ThreadedMission::~ThreadedMission() = default;

ThreadedMissionResult ThreadedMission::run() {
  ThreadedMissionResult result = loop_->run();
  result.rate_hz_requested = rate_hz_;
  result.late_frames = camera_raw_->late_frames();
  return result;
}

}  // namespace semex::pipeline
