// semex_bench_map: renders N frames (default 100) along the fixed loop through the default
// shipyard, turns them into semantic clouds (ground-truth labels as class probabilities,
// confidence 0.8) and fuses the same clouds with OctoMap's own insertPointCloud (discretize
// false and true) and with our `octomap`, `geometric` and `semantic` modes, each at 2 threads
// and at 1 thread, all on the returns only (what OctoMap gets); `semantic_free_rays` adds the
// no-return rays that the mission fuses too (projection.no_return_as_free). Rendering and
// projection are not timed; each fusion call is, on a fresh map per mode. Prints one JSON object:
// per mode `median_ms` and `p95_ms` (2 threads), a `threads_1` object with the same at 1 thread,
// `nodes` and `bytes` of the final map, and `ratios` of each median to `octomap_discretized`
// measured in the same run.
//
//   ./build/profiling/semex_bench_map [--frames 100] [--config FILE] [--set key=value]...

#include <octomap/OcTree.h>
#include <tbb/task_arena.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "pipeline/app_config.hpp"
#include "semex/core/errors.hpp"
#include "semex/core/sample_statistics.hpp"
#include "semex/mapping/map_fuser.hpp"
#include "semex/projection/cloud_projector.hpp"
#include "semex/segmentation/label_probabilities.hpp"
#include "semex/sim/renderer.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Series {
  std::vector<double> ms;
  std::size_t nodes = 0;
  std::size_t bytes = 0;
  std::vector<semex::FusionStats> stats;  // ours only
};

nlohmann::json summary(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  return {{"median_ms", semex::percentile_of_sorted(ms, 0.5)},
          {"p95_ms", semex::percentile_of_sorted(ms, 0.95)}};
}

// Median milliseconds of each phase of our fusion (FusionStats).
nlohmann::json phase_medians(const std::vector<semex::FusionStats>& stats) {
  std::vector<double> keys, endpoints, rays, collect, apply;
  for (const auto& st : stats) {
    keys.push_back(static_cast<double>(st.keys_ns) * 1e-6);
    endpoints.push_back(static_cast<double>(st.endpoints_ns) * 1e-6);
    rays.push_back(static_cast<double>(st.rays_ns) * 1e-6);
    collect.push_back(static_cast<double>(st.collect_ns) * 1e-6);
    apply.push_back(static_cast<double>(st.apply_ns) * 1e-6);
  }
  return {{"keys", semex::median_of(keys)},
          {"endpoints", semex::median_of(endpoints)},
          {"rays", semex::median_of(rays)},
          {"collect", semex::median_of(collect)},
          {"apply", semex::median_of(apply)}};
}

Series run_octomap(const std::vector<semex::SemanticCloud>& clouds,
                   const std::vector<octomap::Pointcloud>& scans,
                   const semex::MappingConfig& config, double max_range, bool discretize) {
  octomap::OcTree tree(config.resolution);
  tree.setProbHit(config.octomap_prob_hit);
  tree.setProbMiss(config.octomap_prob_miss);
  tree.setClampingThresMin(config.clamp_min);
  tree.setClampingThresMax(config.clamp_max);
  Series s;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    const auto& o = clouds[i].origin_W;
    const auto t0 = Clock::now();
    tree.insertPointCloud(scans[i], octomap::point3d(o.x(), o.y(), o.z()), max_range, false,
                          discretize);
    s.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  s.nodes = tree.size();
  s.bytes = tree.memoryUsage();
  return s;
}

Series run_semex(const std::vector<semex::SemanticCloud>& clouds, semex::MappingConfig config,
                 semex::FusionMode mode, int num_classes) {
  config.mode = mode;
  semex::MapFuser fuser(config, num_classes);
  auto tree = semex::make_semantic_octree(config, num_classes);
  Series s;
  for (const auto& cloud : clouds) {
    const auto t0 = Clock::now();
    const semex::FusionResult r = fuser.fuse(cloud, *tree);
    s.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!r.ok()) throw semex::Error("bench: frame rejected: " + r.detail);
    s.stats.push_back(r.stats);
  }
  s.nodes = tree->size();
  s.bytes = tree->memoryUsage();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Map fusion benchmark: ms per frame, ours against OctoMap's insertPointCloud"};
  int frames = 100;
  std::string config_file = semex::app::default_config_path().string();
  std::vector<std::string> sets;
  app.add_option("--frames", frames, "Frames rendered and fused")->check(CLI::PositiveNumber);
  app.add_option("--config", config_file, "Root configuration file");
  app.add_option("--set", sets, "Override a config key (key.path=value)");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto config = semex::app::load_app_config(config_file, sets);
    const int K = config.classes.size();
    const semex::Renderer renderer(config.scene, config.camera, config.sky_class);
    const semex::CloudProjector projector(config.projection, config.camera.intrinsics(), K);

    std::vector<semex::SemanticCloud> clouds;
    std::vector<octomap::Pointcloud> scans;
    std::vector<double> points;
    for (int i = 0; i < frames; ++i) {
      semex::Frame frame;
      frame.id = static_cast<std::uint64_t>(i);
      renderer.render_frame(semex::bench::loop_pose(config.scene.workspace, i, frames),
                            static_cast<std::uint64_t>(i), frame);
      frame.class_probs = semex::label_probabilities(frame.labels, K, 0.8f);
      semex::ProjectionResult r = projector.project(frame);
      if (!r.ok()) throw semex::Error("bench: projection rejected: " + r.detail);
      octomap::Pointcloud scan;
      scan.reserve(r.cloud.points.size());
      for (const auto& p : r.cloud.points) scan.push_back(p.x(), p.y(), p.z());
      points.push_back(static_cast<double>(r.cloud.points.size()));
      scans.push_back(std::move(scan));
      clouds.push_back(std::move(r.cloud));
    }

    // OctoMap gets the returns only, so the comparison runs on returns only too; the
    // no-return rays the mission also fuses (projection.no_return_as_free) are timed on
    // their own as `semantic_free_rays`.
    std::vector<semex::SemanticCloud> returns_only = clouds;
    std::vector<double> free_rays;
    for (semex::SemanticCloud& c : returns_only) {
      free_rays.push_back(static_cast<double>(c.free_ray_ends.size()));
      c.free_ray_ends.clear();
    }
    const double max_range = config.camera.max_range;
    struct Mode {
      const char* name;
      std::function<Series()> run;
    };
    const std::vector<Mode> modes = {
        {"octomap",
         [&] { return run_octomap(returns_only, scans, config.mapping, max_range, false); }},
        {"octomap_discretized",
         [&] { return run_octomap(returns_only, scans, config.mapping, max_range, true); }},
        {"semex_octomap",
         [&] { return run_semex(returns_only, config.mapping, semex::FusionMode::kOctomap, K); }},
        {"geometric",
         [&] { return run_semex(returns_only, config.mapping, semex::FusionMode::kGeometric, K); }},
        {"semantic",
         [&] { return run_semex(returns_only, config.mapping, semex::FusionMode::kSemantic, K); }},
        {"semantic_free_rays",
         [&] { return run_semex(clouds, config.mapping, semex::FusionMode::kSemantic, K); }},
    };

    nlohmann::json out;
    std::vector<std::pair<std::string, double>> medians;
    semex::profiling::MachineLoadMeter load;
    for (const Mode& mode : modes) {
      Series two, one;
      tbb::task_arena(2).execute([&] { two = mode.run(); });
      tbb::task_arena(1).execute([&] { one = mode.run(); });
      nlohmann::json m = summary(two.ms);
      m["threads_1"] = summary(one.ms);
      m["nodes"] = two.nodes;
      m["bytes"] = two.bytes;
      if (!two.stats.empty()) {
        m["phases_median_ms"] = phase_medians(two.stats);
        m["threads_1"]["phases_median_ms"] = phase_medians(one.stats);
        std::vector<double> occupied, free;
        for (const auto& st : two.stats) {
          occupied.push_back(static_cast<double>(st.occupied_updates));
          free.push_back(static_cast<double>(st.free_updates));
        }
        m["occupied_updates_median"] = semex::median_of(occupied);
        m["free_updates_median"] = semex::median_of(free);
      }
      medians.emplace_back(mode.name, m["median_ms"].get<double>());
      out[mode.name] = m;
    }
    const double baseline = out["octomap_discretized"]["median_ms"].get<double>();
    for (const auto& [name, median] : medians) out["ratios"][name] = median / baseline;
    out["machine_load"] = semex::bench::machine_load_json(load);
    out["benchmark"] = "map";
    out["frames"] = frames;
    out["resolution"] = config.mapping.resolution;
    out["max_range"] = max_range;
    out["width"] = config.camera.width;
    out["height"] = config.camera.height;
    out["points_per_frame_median"] = semex::median_of(points);
    out["free_rays_per_frame_median"] = semex::median_of(free_rays);
    std::cout << out.dump() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "semex_bench_map: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
