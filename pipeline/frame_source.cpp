#include "pipeline/frame_source.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "profiling/recorder/stage_recorder.hpp"
#include "semex/core/errors.hpp"

namespace semex::pipeline {

std::string_view to_string(ReplayPacing pacing) {
  switch (pacing) {
    case ReplayPacing::kAsFastAsPossible:
      return "as_fast_as_possible";
    case ReplayPacing::kRealTime:
      return "real_time";
  }
  return "?";
}

void ReplayOptions::validate() const {
  // The replay speed: a due time is stamp offset / rate, which must stay a count of
  // nanoseconds (a rate of 1e-12 overflowed it and replayed flat out).
  check_field(std::isfinite(rate) && rate >= kMinReplayRate && rate <= kMaxReplayRate, "rate",
              "must be in [0.001, 1000]");
}

ReplaySource::ReplaySource(const std::filesystem::path& dir, ReplayOptions options)
    : reader_(TumSequenceReader::open(dir, options.read)), options_(std::move(options)) {
  options_.validate();
  if (options_.require_labels && !reader_.has_labels()) {
    throw IoError(dir,
                  "has no labels/: the oracle segmenter (segmentation.backend=oracle) fuses "
                  "ground-truth labels; use the network (backend onnx) for unlabelled data");
  }
}

bool ReplaySource::wait_until_due(std::size_t index) {
  if (options_.pacing == ReplayPacing::kAsFastAsPossible) return !stop_.load();
  const auto now = std::chrono::steady_clock::now();
  if (!start_) start_ = now;  // frame 0 (readable or not) is due at the first call
  // Clamped to a century: a wait past it is no different, and its nanoseconds fit int64.
  constexpr double kLongestWait_s = 100.0 * 365.25 * 86400.0;
  const double offset_s =
      std::clamp((reader_.stamp(index) - reader_.stamp(0)) / options_.rate, 0.0, kLongestWait_s);
  const auto due = *start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(offset_s));
  std::unique_lock lock(stop_mutex_);
  // A condition variable rather than sleep_until, so request_stop() ends the wait at once.
  stop_cv_.wait_until(lock, due, [this] { return stop_.load(); });
  return !stop_.load();
}

std::unique_ptr<Frame> ReplaySource::next() {
  while (index_ < reader_.size()) {
    const std::size_t i = index_;
    if (!wait_until_due(i)) return nullptr;
    ++index_;
    const std::int64_t started = profiling::steady_now_ns();
    try {
      auto frame = reader_.read(i);
      frame->at(Stage::kCapture).started_ns = started;
      return frame;
    } catch (const IoError& e) {
      spdlog::warn("replay {}: skipping unreadable frame {} (stamp {:.6f}): {}",
                   reader_.directory().string(), i, reader_.stamp(i), e.what());
      unreadable_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  return nullptr;
}

void ReplaySource::request_stop() {
  {
    // Under the mutex, so a waiter between its predicate check and its wait cannot miss it.
    const std::lock_guard lock(stop_mutex_);
    stop_.store(true);
  }
  stop_cv_.notify_all();
}

GeneratorSource::GeneratorSource(PinholeCamera camera, Generator generator,
                                 std::optional<std::size_t> size)
    : camera_(std::move(camera)), generator_(std::move(generator)), size_(size) {
  if (!generator_) throw Error("GeneratorSource: no generator given");
}

std::unique_ptr<Frame> GeneratorSource::next() {
  if (ended_ || stop_.load(std::memory_order_acquire)) return nullptr;
  auto frame = generator_();
  if (!frame) ended_ = true;
  return frame;
}

}  // namespace semex::pipeline
