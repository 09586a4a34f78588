#include "pipeline/app/cli_app.hpp"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "pipeline/app/dataset_command.hpp"
#include "pipeline/app/eval_seg_command.hpp"
#include "pipeline/app/experiment_command.hpp"
#include "pipeline/app/global_options.hpp"
#include "pipeline/app/map_command.hpp"
#include "pipeline/app/observable_command.hpp"
#include "pipeline/app/profile_command.hpp"
#include "pipeline/app/record_command.hpp"
#include "pipeline/app/render_command.hpp"
#include "pipeline/app/run_command.hpp"
#include "pipeline/app/stress_command.hpp"
#include "pipeline/app_config.hpp"
#include "semex/core/errors.hpp"

namespace semex::app {

int run_cli(int argc, char** argv) {
  CLI::App app{
      "semex: real-time volumetric-semantic exploration and mapping for drones.\n"
      "Configuration: YAML (config/default.yaml and the files it includes); any key can be\n"
      "overridden with --set key.path=value. Exit status: 0 ok, 1 failure, 2 usage or\n"
      "configuration error."};
  GlobalOptions global;
  global.config_file = default_config_path().string();
  app.add_option("--config", global.config_file, "Root configuration file")->capture_default_str();
  app.add_option("--set", global.assignments,
                 "Override a configuration key, e.g. --set camera.hfov_deg=80 (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  // A callback, not a plain flag: subcommands run during parse(), so the level must be set
  // as soon as the flag is seen (it has to come before the subcommand).
  app.add_flag_callback(
      "-v,--verbose", [] { spdlog::set_level(spdlog::level::debug); },
      "Debug logging (give before the subcommand)");
  // No require_subcommand(): CLI11 checks it before unknown words, so `semex frobnicate`
  // would say "a subcommand is required" instead of naming the word.
  app.require_subcommand(0, 1);
  app.fallthrough();
  add_render_command(app, global);
  add_record_command(app, global);
  add_map_command(app, global);
  add_run_command(app, global);
  add_profile_command(app, global);
  add_experiment_command(app, global);
  add_dataset_command(app, global);
  add_eval_seg_command(app, global);
  add_stress_command(app, global);
  add_observable_command(app, global);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  } catch (const ConfigError& e) {
    spdlog::error("configuration error: {}", e.what());
    return kExitUsage;
  } catch (const UsageError& e) {
    spdlog::error("usage error: {}", e.what());
    return kExitUsage;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return kExitFailure;
  } catch (const std::exception& e) {
    spdlog::error("unexpected error: {}", e.what());
    return kExitFailure;
  }
  if (app.get_subcommands().empty()) {
    std::cerr
        << app.help()
        << "\nerror: a subcommand is required (run, profile, map, record, render, experiment, "
           "dataset, eval-seg, stress, observable)\n";
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace semex::app
