#include "pipeline/app/record_command.hpp"

#include <spdlog/spdlog.h>

#include <memory>

#include "pipeline/app/global_options.hpp"
#include "pipeline/app/output_set.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "pipeline/app/waypoint_flight.hpp"
#include "pipeline/app_config.hpp"
#include "semex/core/errors.hpp"
#include "semex/io/tum_sequence_writer.hpp"
#include "semex/sim/depth_noise.hpp"
#include "semex/sim/renderer.hpp"

namespace semex::app {
namespace {

struct RecordOptions {
  std::string waypoints;
  std::string out_dir;
  std::uint64_t seed = 1;
  bool overwrite = false;
  bool no_labels = false;
};

void run_record(const GlobalOptions& global, const RecordOptions& opt) {
  AppConfig config = load_app_config(global.config_file, global.assignments);
  const WaypointFlight flown = fly_waypoint_file(config, opt.waypoints);
  const Flight& flight = flown.flight;
  const Renderer renderer(config.scene, config.camera, config.sky_class);

  TumWriteOptions write_options;
  write_options.overwrite = opt.overwrite;
  write_options.write_labels = !opt.no_labels;
  create_output_directory(opt.out_dir);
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
               writer.frames_written(), flight.poses.size(), recorded_s, flown.path_length,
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
