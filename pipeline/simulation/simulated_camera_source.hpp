#pragma once
// The closed loop's camera (docs/architecture.md, Stages and threads): renders the simulated scene
// from the FlightController's vehicle, one frame per period of the capture rate, stepping the
// vehicle by one period per frame, so sim time is frames / rate whatever the wall clock does.
//
// Pacing (pipeline.pacing): kRealTime releases frame i no earlier than one period after
// frame i-1 on the steady clock; a frame that is late (the pipeline pushed back under
// `block`) re-anchors the schedule instead of bursting to catch up, so the achieved rate
// shows the backpressure. A vehicle at the end of its path hovers and is rendered there, as
// a real drone waiting for its planner would be. kFast releases frames as soon as asked and,
// at the end of a path, waits for the planner's next path instead of rendering the hover.
//
// next() returns nullptr once the flight was ended (FlightController::end: the mission is
// over) or stop was requested.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>

#include "pipeline/frame_source.hpp"
#include "pipeline/pipeline_config.hpp"
#include "pipeline/simulation/flight_controller.hpp"
#include "semex/sim/renderer.hpp"

namespace semex::pipeline {

class SimulatedCameraSource final : public FrameSource {
 public:
  // `renderer` and `flight` must outlive the source. rate_hz: frames per second (positive,
  // finite; semex::Error otherwise). noise_seed: the depth noise of frame i is seeded with
  // frame_noise_seed(noise_seed, i), as the sequential mission does.
  SimulatedCameraSource(const Renderer& renderer, FlightController& flight, CapturePacing pacing,
                        double rate_hz, std::uint64_t noise_seed);

  [[nodiscard]] std::unique_ptr<Frame> next() override;
  [[nodiscard]] PinholeCamera camera() const override { return renderer_.camera(); }
  void request_stop() override;

  [[nodiscard]] std::uint64_t frames() const { return next_id_; }
  // Frames whose release came later than their period (backpressure or slow rendering).
  [[nodiscard]] std::uint64_t late_frames() const { return late_.load(); }

 private:
  // Waits for the next release time; false when stop was requested meanwhile.
  [[nodiscard]] bool wait_until_due();
  [[nodiscard]] bool stopped() const { return stop_.load(std::memory_order_acquire); }

  const Renderer& renderer_;
  FlightController& flight_;
  CapturePacing pacing_;
  std::chrono::steady_clock::duration period_;
  std::uint64_t noise_seed_;
  std::uint64_t next_id_ = 0;
  std::optional<std::chrono::steady_clock::time_point> due_;
  std::atomic<std::uint64_t> late_{0};
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  std::atomic<bool> stop_{false};
};

}  // namespace semex::pipeline
