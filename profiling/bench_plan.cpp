// semex_bench_plan: planning time per iteration for each gain on the same map states.
//
// Flies the configured mission (seed 0) for --states x --every iterations and keeps the map
// and vehicle pose after every --every-th one. Then, for every gain (bircher, occupancy, semantic,
// semantic_frontier), it builds the planner's grid of each state (not timed:
// in a run the mapping stage keeps it up to date) and times --plans plans from the state's
// pose with different seeds. Prints one JSON object: per gain `median_ms`, `p95_ms`,
// `nodes_median`, `samples_median`, `gain_ms_median` (of which view gains), and
// `ratio_semantic_to_bircher` (median over median, same run); and `global`: a global
// re-positioning plan (GlobalPlanner, the configured gain) from each state, timed --plans
// times with a fresh planner: `median_ms`, `p95_ms`, `p99_ms`, `found` (share of states with a
// goal), `distance_ms_median` and `settled_median` (the Dijkstra: time and cells), `gain_ms_median`
// and `evaluated_median` (the view gains: time and count). The default settings are those of
// config/planner.yaml.
//
//   ./build/profiling/semex_bench_plan [--states 40] [--every 1] [--plans 5] [--config FILE]
//                                      [--set k=v]...

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "pipeline/app_config.hpp"
#include "pipeline/exploration_mission.hpp"
#include "semex/core/errors.hpp"
#include "semex/core/sample_statistics.hpp"
#include "semex/planning/global_planner.hpp"

namespace {

struct MapState {
  std::unique_ptr<semex::SemanticOcTree> tree;
  Eigen::Vector3d position;
  double yaw = 0.0;
  std::size_t poses = 0;  // trajectory poses flown up to this state
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Planning time per iteration for each gain on the same map states"};
  std::string config_file = semex::app::default_config_path().string();
  std::vector<std::string> sets;
  int states = 40;
  int every = 1;
  int plans = 5;
  cli.add_option("--config", config_file);
  cli.add_option("--set", sets)->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cli.add_option("--states", states, "Map states (mission iterations)")
      ->check(CLI::Range(1, 10000));
  cli.add_option("--every", every,
                 "Keep the map state of every N-th iteration (--states counts the kept ones): "
                 "states from late in a long mission")
      ->check(CLI::Range(1, 1000));
  cli.add_option("--plans", plans, "Plans per state and gain")->check(CLI::Range(1, 1000));
  CLI11_PARSE(cli, argc, argv);
  // The JSON on stdout is the output: the mission's progress lines (spdlog writes to
  // stdout) would break it, so only warnings and errors are logged.
  spdlog::set_level(spdlog::level::warn);

  try {
    const semex::app::AppConfig config = semex::app::load_app_config(config_file, sets);
    semex::MissionConfig mc = semex::app::mission_config(config);
    semex::ExplorationMission mission(mc, 0);
    std::vector<MapState> snapshots;
    (void)mission.start();
    for (int i = 0; i < states * every && mission.termination() == semex::Termination::kRunning;
         ++i) {
      (void)mission.iterate();
      if ((i + 1) % every != 0) continue;
      const Eigen::Isometry3d T = mission.trajectory().back().T_W_B;
      snapshots.push_back({std::make_unique<semex::SemanticOcTree>(mission.map()), T.translation(),
                           std::atan2(T.linear()(1, 0), T.linear()(0, 0)),
                           mission.trajectory().size()});
    }

    nlohmann::json out;
    semex::profiling::MachineLoadMeter load;
    out["states"] = snapshots.size();
    out["every"] = every;
    out["plans_per_state"] = plans;
    const semex::Aabb& ws = config.scene.workspace;
    const semex::ViewFrustum frustum = semex::ViewFrustum::of_camera(
        config.camera.intrinsics(), config.camera.T_B_C(), config.planner.gain_range);
    // The planner's grid of a state (not timed), with the cells the vehicle's box has been
    // in marked as the mission marks them.
    const auto grid_of = [&](const MapState& s, const semex::PlannerConfig& pc) {
      semex::ExplorationGrid grid(ws.min.cast<double>(), ws.max.cast<double>(),
                                  config.mapping.resolution, config.mapping.occupied_threshold,
                                  semex::VoxelGainModel(pc.gain, pc.class_weights),
                                  pc.surface_radius);
      grid.rebuild(*s.tree);
      const semex::NbvPlanner probe(pc, frustum, config.vehicle.body_half_extents, 0);
      for (std::size_t i = 0; i < s.poses; ++i) {
        grid.mark_flown(mission.trajectory()[i].T_W_B.translation(), probe.check_half_extents());
      }
      return grid;
    };
    for (semex::GainKind kind : {semex::GainKind::kBircher, semex::GainKind::kOccupancy,
                                 semex::GainKind::kSemantic, semex::GainKind::kSemanticFrontier}) {
      semex::PlannerConfig pc = config.planner;
      pc.gain = kind;
      std::vector<double> ms, gain_ms, nodes, samples;
      for (const MapState& s : snapshots) {
        const semex::ExplorationGrid grid = grid_of(s, pc);
        for (int k = 0; k < plans; ++k) {
          semex::NbvPlanner planner(pc, frustum, config.vehicle.body_half_extents,
                                    static_cast<std::uint64_t>(k) + 1);
          const semex::PlanResult r = planner.plan(grid, s.position, s.yaw);
          ms.push_back(static_cast<double>(r.total_ns) / 1e6);
          gain_ms.push_back(static_cast<double>(r.gain_ns) / 1e6);
          nodes.push_back(static_cast<double>(r.nodes));
          samples.push_back(static_cast<double>(r.samples));
        }
      }
      std::sort(ms.begin(), ms.end());
      out[std::string(semex::to_string(kind))] = {
          {"median_ms", semex::percentile_of_sorted(ms, 0.5)},
          {"p95_ms", semex::percentile_of_sorted(ms, 0.95)},
          {"gain_ms_median", semex::median_of(gain_ms)},
          {"nodes_median", semex::median_of(nodes)},
          {"samples_median", semex::median_of(samples)}};
    }
    {
      const semex::PlannerConfig& pc = config.planner;
      std::vector<double> ms, settled, evaluated, distance_ms, gain_ms;
      std::size_t found = 0;
      for (const MapState& s : snapshots) {
        const semex::ExplorationGrid grid = grid_of(s, pc);
        const semex::NbvPlanner local(pc, frustum, config.vehicle.body_half_extents, 0);
        for (int k = 0; k < plans; ++k) {
          semex::GlobalPlanner global(local);  // fresh: no clusters remembered as spent
          const semex::GlobalPlan g = global.plan(grid, s.position);
          ms.push_back(static_cast<double>(g.total_ns) / 1e6);
          settled.push_back(static_cast<double>(g.settled));
          distance_ms.push_back(static_cast<double>(g.distance_ns) / 1e6);
          gain_ms.push_back(static_cast<double>(g.gain_ns) / 1e6);
          evaluated.push_back(static_cast<double>(g.evaluated));
          if (k == 0 && g.found) ++found;
        }
      }
      std::sort(ms.begin(), ms.end());
      out["global"] = {
          {"gain", std::string(semex::to_string(pc.gain))},
          {"median_ms", semex::percentile_of_sorted(ms, 0.5)},
          {"p95_ms", semex::percentile_of_sorted(ms, 0.95)},
          {"p99_ms", semex::percentile_of_sorted(ms, 0.99)},
          {"found", static_cast<double>(found) / std::max<std::size_t>(1, snapshots.size())},
          {"distance_ms_median", semex::median_of(distance_ms)},
          {"gain_ms_median", semex::median_of(gain_ms)},
          {"settled_median", semex::median_of(settled)},
          {"evaluated_median", semex::median_of(evaluated)}};
    }
    out["ratio_semantic_to_bircher"] =
        out["semantic"]["median_ms"].get<double>() / out["bircher"]["median_ms"].get<double>();
    out["machine_load"] = semex::bench::machine_load_json(load);
    std::cout << out.dump(2) << "\n";
  } catch (const semex::Error& e) {
    std::cerr << "semex_bench_plan: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
