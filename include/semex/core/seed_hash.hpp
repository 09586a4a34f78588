#pragma once
// Counter-based seeds: the random streams of the simulator's depth noise, the oracle
// segmenter's confusion and the fault injection derive from (seed, frame id) alone, never
// from thread scheduling, so a run is reproducible from its seed.

#include <cstdint>

namespace semex {

[[nodiscard]] inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The noise seed of frame `frame_id` of a recording made with `seed`: distinct per frame,
// so noise is independent across frames, and reproducible from (seed, frame id).
[[nodiscard]] inline std::uint64_t frame_noise_seed(std::uint64_t seed, std::uint64_t frame_id) {
  return splitmix64(seed) ^ splitmix64(frame_id + 0x632BE59BD9B4E019ull);
}

}  // namespace semex
