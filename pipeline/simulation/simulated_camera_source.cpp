#include "pipeline/simulation/simulated_camera_source.hpp"

#include <cmath>

#include "profiling/recorder/stage_recorder.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/depth_noise.hpp"

namespace semex::pipeline {
namespace {

std::chrono::steady_clock::duration period_of(double rate_hz) {
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) {
    throw Error("simulated camera: the capture rate must be positive and finite");
  }
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / rate_hz));
}

// How often a fast-paced capture waiting for the planner re-checks the stop flag.
constexpr std::chrono::milliseconds kPathWaitSlice{20};

}  // namespace

SimulatedCameraSource::SimulatedCameraSource(const Renderer& renderer, FlightController& flight,
                                             CapturePacing pacing, double rate_hz,
                                             std::uint64_t noise_seed)
    : renderer_(renderer),
      flight_(flight),
      pacing_(pacing),
      period_(period_of(rate_hz)),
      noise_seed_(noise_seed) {}

bool SimulatedCameraSource::wait_until_due() {
  if (pacing_ == CapturePacing::kFast) return !stopped();
  const auto now = std::chrono::steady_clock::now();
  if (!due_) {
    due_ = now;  // the first frame is due at the first call
  } else {
    *due_ += period_;
    if (*due_ < now) {
      late_.fetch_add(1, std::memory_order_relaxed);
      due_ = now;  // late: start a new schedule here rather than burst to catch up
    }
  }
  std::unique_lock lock(stop_mutex_);
  stop_cv_.wait_until(lock, *due_, [this] { return stopped(); });
  return !stopped();
}

std::unique_ptr<Frame> SimulatedCameraSource::next() {
  if (stopped() || flight_.ended()) return nullptr;
  if (pacing_ == CapturePacing::kFast && next_id_ > 0) {
    // The simulator waits for the planner instead of rendering a hover.
    while (!flight_.wait_for_path(kPathWaitSlice)) {
      if (stopped() || flight_.ended()) return nullptr;
    }
  }
  if (!wait_until_due() || flight_.ended()) return nullptr;
  const std::int64_t started = profiling::steady_now_ns();
  const StampedPose pose = next_id_ == 0 ? flight_.current() : flight_.step();
  auto frame = std::make_unique<Frame>();
  frame->id = next_id_++;
  frame->stamp = pose.stamp;
  renderer_.render_frame(pose.T_W_B, frame_noise_seed(noise_seed_, frame->id), *frame);
  frame->at(Stage::kCapture).started_ns = started;
  return frame;
}

void SimulatedCameraSource::request_stop() {
  {
    const std::lock_guard lock(stop_mutex_);
    stop_.store(true, std::memory_order_release);
  }
  stop_cv_.notify_all();
  flight_.wake();
}

}  // namespace semex::pipeline
