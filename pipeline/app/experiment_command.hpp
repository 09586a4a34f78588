#pragma once
// `semex experiment`: the paper's comparison of information gains. Runs `semex run` once per
// (method, seed) as independent child processes, a few at a time, resumable (a run with a
// finished summary.json is not redone), and writes the aggregated report (experiment.md,
// CSV tables, plots; see experiment_report.hpp). `semex experiment merge` writes the same
// report from run directories gathered from several machines.
//
// Layout: <out>/runs/<method>/seed_<S>/{metrics.csv, summary.json, log.txt, ...}; the report
// goes into <out>/.

#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace semex::app {

struct GlobalOptions;

// A gain configuration under comparison: its name (the run folder) and the --set
// assignments that select it.
struct ExperimentMethod {
  std::string name;
  std::string description;
  std::vector<std::string> assignments;
};

// The paper's gains (bircher; occupancy and semantic with uniform and vessel-biased weights,
// each on our map's clamping and on [0.01, 0.99]) and ours
// (semantic_frontier, uniform and vessel-biased), in the tables' order.
[[nodiscard]] std::vector<ExperimentMethod> experiment_methods();

// A comma list of method names, in the given order. Throws UsageError naming an unknown or
// repeated name (and listing the known ones), or for an empty list.
[[nodiscard]] std::vector<ExperimentMethod> select_methods(std::string_view list);

// "0-9", "1,3,5", "0-4,7,10-12": whole numbers >= 0 and inclusive ranges N-M (N <= M), in
// the order given. Throws UsageError for anything else, a repeated seed, or more than
// kMaxSeeds seeds.
inline constexpr std::size_t kMaxSeeds = 100000;
[[nodiscard]] std::vector<std::uint64_t> parse_seed_spec(std::string_view spec);

// The child's arguments after argv[0]: the parent's --config and --set assignments, then the
// method's (later ones win), then `run --seed S --iterations T --out DIR`.
[[nodiscard]] std::vector<std::string> run_arguments(const GlobalOptions& global,
                                                     const ExperimentMethod& method,
                                                     std::uint64_t seed, int iterations,
                                                     const std::filesystem::path& run_dir);

// A word for sh: in single quotes, each ' as '\''.
[[nodiscard]] std::string shell_quote(std::string_view word);

struct ExperimentOptions {
  std::filesystem::path out;
  std::string seeds = "0-9";
  int iterations = 2000;  // as the paper
  int jobs = 1;
  std::string methods;            // empty: all
  std::filesystem::path program;  // the `semex` to run; empty: this executable
  // The yardstick L* (m) of the report's class target (ReportOptions::reference_path_m).
  std::optional<double> reference_path_m;
};

// `--print-jobs`: one self-contained sh command per (method, seed) that is not complete yet,
// in the order run_experiment would start them: it makes the run's folder and runs the
// child `semex run` there with its log in log.txt, with absolute paths (the program, the
// config, the folder), so it runs from any directory, on any machine that sees the same
// paths: GNU parallel (locally or with --sshlogin), a Slurm array job (one line per task),
// or xargs. `semex experiment merge --out DIR` then writes the report.
[[nodiscard]] std::vector<std::string> experiment_job_commands(const GlobalOptions& global,
                                                               const ExperimentOptions& options);

struct ExperimentOutcome {
  std::size_t planned = 0;           // (method, seed) pairs asked for
  std::size_t skipped = 0;           // already complete before this call
  std::size_t completed = 0;         // finished in this call
  std::size_t failed = 0;            // ended in failure (or could not start)
  std::size_t not_run = 0;           // never started: stop requested, or the method's config failed
  bool stopped = false;              // a stop was requested
  bool report_has_failures = false;  // failed or unreadable runs in the report (any call)
};

// Runs the experiment and writes the report into options.out (also after a stop). Throws
// UsageError for bad options. `stop_requested` is polled while runs go on (the command passes
// its SIGINT/SIGTERM flag).
[[nodiscard]] ExperimentOutcome run_experiment(const GlobalOptions& global,
                                               const ExperimentOptions& options,
                                               const std::function<bool()>& stop_requested);

void add_experiment_command(CLI::App& app, const GlobalOptions& global);

}  // namespace semex::app
