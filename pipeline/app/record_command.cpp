#include "pipeline/app/record_command.hpp"

#include <spdlog/spdlog.h>

#include <memory>

#include "pipeline/app/app_config.hpp"
#include "pipeline/app/global_options.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "semex/core/errors.hpp"
#include "semex/io/tum_sequence_writer.hpp"
#include "semex/sim/depth_noise.hpp"
#include "semex/sim/renderer.hpp"
#include "semex/sim/vehicle.hpp"
#include "semex/sim/waypoint_file.hpp"

namespace semex::app {
namespace {

struct RecordOptions {
  std::string waypoints;
  std::string out_dir;
  std::uint64_t seed = 1;
  bool overwrite = false;
  bool no_labels = false;
};

// Generous bound on the flight time: every leg at a quarter of v_max plus every turn at a
// quarter of the yaw rate, so a feasible path always completes and a stuck one still ends.
double flight_timeout(const std::vector<Waypoint>& path, const VehicleConfig& v) {
  double t = 10.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    t += 4.0 * (path[i].position - path[i - 1].position).norm() / v.v_max;
    t += 4.0 * M_PI / v.yaw_rate_max();
  }
  return t;
}

void run_record(const GlobalOptions& global, const RecordOptions& opt) {
  AppConfig config = load_app_config(global.config_file, global.assignments);
  const std::vector<Waypoint> path = read_waypoint_file(opt.waypoints);
  for (const auto& w : path) {
    if (!config.scene.workspace.contains(w.position.cast<float>())) {
      spdlog::warn("waypoint ({:.2f}, {:.2f}, {:.2f}) lies outside the workspace", w.position.x(),
                   w.position.y(), w.position.z());
    }
  }
  const Renderer renderer(config.scene, config.camera, config.sky_class);
  Vehicle vehicle(config.vehicle, path.front());
  vehicle.set_path({path.begin() + 1, path.end()});
  const Flight flight = vehicle.fly(config.camera.rate_hz, flight_timeout(path, config.vehicle));
  if (!flight.done) {
    spdlog::warn(
        "the flight did not reach every waypoint within its time bound; recording "
        "what was flown");
  }

  TumWriteOptions write_options;
  write_options.overwrite = opt.overwrite;
  write_options.write_labels = !opt.no_labels;
  TumSequenceWriter writer(opt.out_dir, renderer.camera(), write_options);
  const StopSignal stop;
  std::uint64_t id = 0;
  for (const StampedPose& pose : flight.poses) {
    if (stop.requested()) {
      spdlog::warn("stop requested: closing the sequence after {} frames", id);
      break;
    }
    Frame frame;
    frame.id = id;
    frame.stamp = pose.stamp;
    renderer.render_frame(pose.T_W_B, frame_noise_seed(opt.seed, id), frame);
    writer.write(frame);
    ++id;
    if (id % 50 == 0) spdlog::info("recorded {} / {} frames", id, flight.poses.size());
  }
  writer.close();
  const double recorded_s = id == 0 ? 0.0 : flight.poses[id - 1].stamp - flight.poses.front().stamp;
  spdlog::info("recorded {} of {} frames ({:.1f} s of a {:.1f} m flight) into {}",
               writer.frames_written(), flight.poses.size(), recorded_s, vehicle.path_length(),
               opt.out_dir);
}

}  // namespace

void add_record_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<RecordOptions>();
  CLI::App* cmd = app.add_subcommand(
      "record",
      "Fly the simulated vehicle along waypoints (one 'x y z yaw_deg' per line) and write a "
      "TUM RGB-D sequence (rgb/, depth/, labels/, *.txt, groundtruth.txt, calibration.yaml) "
      "at the camera rate");
  cmd->add_option("--waypoints", opt->waypoints, "Waypoint file")->required();
  cmd->add_option("--out", opt->out_dir, "Output directory of the sequence")->required();
  cmd->add_option("--seed", opt->seed, "Seed of the depth noise")->capture_default_str();
  cmd->add_flag("--overwrite", opt->overwrite, "Replace a sequence already in --out");
  cmd->add_flag("--no-labels", opt->no_labels, "Do not write labels/ (as a real camera)");
  cmd->callback([&global, opt] { run_record(global, *opt); });
}

}  // namespace semex::app
