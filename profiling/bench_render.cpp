// semex_bench_render: renders a 512 x 288 RGB-D + labels frame at poses along a fixed loop
// around the vessel in the default shipyard, and prints one JSON object with the median and
// p95 time per frame (ms) over the timed frames.
//
//   ./build/profiling/semex_bench_render [--frames 200] [--threads 2] [--config FILE]

#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "bench_support.hpp"
#include "pipeline/app_config.hpp"
#include "semex/core/sample_statistics.hpp"
#include "semex/sim/renderer.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Render benchmark: ms per 512 x 288 frame"};
  int frames = 200, warmup = 10, threads = 2;
  std::string config_file = semex::app::default_config_path().string();
  app.add_option("--frames", frames, "Timed frames")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "Untimed frames first")->check(CLI::NonNegativeNumber);
  app.add_option("--threads", threads, "oneTBB threads")->check(CLI::PositiveNumber);
  app.add_option("--config", config_file, "Root configuration file");
  CLI11_PARSE(app, argc, argv);

  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const auto config = semex::app::load_app_config(config_file, {});
  const semex::Renderer renderer(config.scene, config.camera, config.sky_class);

  std::vector<double> ms;
  ms.reserve(frames);
  std::size_t valid_depth = 0;
  semex::profiling::MachineLoadMeter load;
  for (int i = 0; i < warmup + frames; ++i) {
    const Eigen::Isometry3d T_W_B =
        semex::bench::loop_pose(config.scene.workspace, i, warmup + frames);
    const auto t0 = std::chrono::steady_clock::now();
    const semex::RenderedImages images = renderer.render_body(T_W_B, static_cast<std::uint64_t>(i));
    const auto t1 = std::chrono::steady_clock::now();
    if (i >= warmup) {
      ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      valid_depth += static_cast<std::size_t>(cv::countNonZero(images.depth));
    }
  }
  std::sort(ms.begin(), ms.end());
  nlohmann::json out;
  out["machine_load"] = semex::bench::machine_load_json(load);
  out["benchmark"] = "render";
  out["width"] = config.camera.width;
  out["height"] = config.camera.height;
  out["threads"] = threads;
  out["frames"] = frames;
  out["triangles"] = config.scene.geometry().triangles.size();
  out["median_ms"] = semex::percentile_of_sorted(ms, 0.5);
  out["p95_ms"] = semex::percentile_of_sorted(ms, 0.95);
  out["min_ms"] = ms.front();
  out["max_ms"] = ms.back();
  out["valid_depth_fraction"] =
      static_cast<double>(valid_depth) /
      (static_cast<double>(frames) * config.camera.width * config.camera.height);
  std::cout << out.dump() << std::endl;
  return 0;
}
