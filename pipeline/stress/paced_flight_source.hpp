#pragma once
// The stress run's camera: the simulated vehicle flies a waypoint loop (closed back to its
// first waypoint if the file does not close it) once, at `rate_hz`, and the source renders
// frame i at pose i, repeating the loop for as long as it is asked (frame ids and stamps run
// on: stamp_i = i / rate_hz). Frames are released on the steady clock at rate_hz: frame 0 at
// the first call, each later frame one period after the previous one was released, never
// early; when rendering or the consumer is late, the next frame comes at once and the one
// after it a full period later (no burst to catch up, so a slow pipeline shows as an
// achieved rate below the request).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

#include "pipeline/frame_source.hpp"
#include "semex/sim/renderer.hpp"
#include "semex/sim/vehicle.hpp"
#include "semex/sim/waypoint.hpp"

namespace semex::pipeline {

class PacedFlightSource final : public FrameSource {
 public:
  // Flies the loop at once (throws semex::Error for fewer than 2 waypoints or a rate that is
  // not positive and finite, and what Vehicle throws).
  PacedFlightSource(const Scene& scene, const CameraConfig& camera, int sky_class,
                    const VehicleConfig& vehicle, std::vector<Waypoint> loop, double rate_hz,
                    std::uint64_t seed);

  [[nodiscard]] std::unique_ptr<Frame> next() override;
  [[nodiscard]] PinholeCamera camera() const override { return renderer_.camera(); }
  void request_stop() override;

  [[nodiscard]] double rate_hz() const { return rate_hz_; }
  // Poses of one loop (the first one is not repeated by later loops).
  [[nodiscard]] std::size_t loop_frames() const { return poses_.size(); }
  [[nodiscard]] std::uint64_t released() const { return index_.load(std::memory_order_relaxed); }
  // Steady-clock time of the first and the latest release (nullopt before the first).
  [[nodiscard]] std::optional<std::chrono::steady_clock::time_point> first_release() const;
  [[nodiscard]] std::optional<std::chrono::steady_clock::time_point> last_release() const;

 private:
  [[nodiscard]] bool wait_until(std::chrono::steady_clock::time_point due);

  Renderer renderer_;
  std::vector<StampedPose> poses_;
  double rate_hz_;
  std::chrono::steady_clock::duration period_;
  std::uint64_t seed_;
  std::atomic<std::uint64_t> index_{0};
  std::optional<std::chrono::steady_clock::time_point> due_;
  mutable std::mutex mutex_;  // guards first_, last_ and the stop wait
  std::optional<std::chrono::steady_clock::time_point> first_;
  std::optional<std::chrono::steady_clock::time_point> last_;
  std::condition_variable stop_cv_;
  bool stop_ = false;
};

}  // namespace semex::pipeline
