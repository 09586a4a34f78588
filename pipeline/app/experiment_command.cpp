#include "pipeline/app/experiment_command.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <system_error>

#include "pipeline/app/cli_app.hpp"
#include "pipeline/app/experiment_report.hpp"
#include "pipeline/app/global_options.hpp"
#include "pipeline/app/process_runner.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "semex/core/errors.hpp"
#include "semex/core/number_text.hpp"
#include "semex/core/text_trim.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::uint64_t parse_seed(std::string_view token, std::string_view spec) {
  const std::optional<long long> value = parse_integer(token);
  if (!value || *value < 0 || token.empty() || token.front() == '+') {
    throw UsageError("--seeds '" + std::string(spec) + "': '" + std::string(token) +
                     "' is not a seed (a whole number >= 0)");
  }
  return static_cast<std::uint64_t>(*value);
}

std::string known_method_names() {
  std::string names;
  for (const ExperimentMethod& m : experiment_methods())
    names += (names.empty() ? "" : ", ") + m.name;
  return names;
}

std::vector<std::string> method_order() {
  std::vector<std::string> order;
  for (const ExperimentMethod& m : experiment_methods()) order.push_back(m.name);
  return order;
}

struct PlannedRun {
  const ExperimentMethod* method = nullptr;
  std::uint64_t seed = 0;
  fs::path dir;
};

// Reads a finished run's summary.json for the progress line; nullopt when it cannot (the
// report says why in detail).
std::optional<nlohmann::json> try_read_summary(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(std::string{std::istreambuf_iterator<char>(in), {}});
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

std::string summary_text(const fs::path& dir) {
  const std::optional<nlohmann::json> s = try_read_summary(dir);
  if (!s || !s->is_object()) return "";
  std::string text;
  if (s->contains("termination") && (*s)["termination"].is_string()) {
    text += (*s)["termination"].get<std::string>();
  }
  if (s->contains("iterations") && (*s)["iterations"].is_number()) {
    text += ", " + std::to_string((*s)["iterations"].get<long long>()) + " iterations";
  }
  if (s->contains("coverage_total") && (*s)["coverage_total"].is_number()) {
    text += fmt::format(", total coverage {:.3f}", (*s)["coverage_total"].get<double>());
  }
  return text;
}

// A run done before with fewer iterations than now asked for is still skipped (its data are
// complete for what it was asked); say so, since the tables would mix run lengths.
void warn_if_shorter(const PlannedRun& run, int iterations) {
  const std::optional<nlohmann::json> s = try_read_summary(run.dir);
  if (!s || !s->is_object() || !s->contains("iterations") || !(*s)["iterations"].is_number())
    return;
  const long long done = (*s)["iterations"].get<long long>();
  const bool ran_out = s->contains("termination") && (*s)["termination"] == "iterations";
  if (ran_out && done < iterations) {
    spdlog::warn(
        "{} seed {}: kept from an earlier call with {} iterations (< --iterations {}); delete {} "
        "to redo it",
        run.method->name, run.seed, done, iterations, run.dir.string());
  }
}

std::string duration_text(Clock::duration d) {
  const long long s = std::chrono::duration_cast<std::chrono::seconds>(d).count();
  if (s < 60) return std::to_string(s) + " s";
  if (s < 3600) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
}

void validate(const ExperimentOptions& o) {
  if (o.out.empty()) throw UsageError("experiment: --out DIR is required");
  if (o.iterations < 1) throw UsageError("--iterations must be >= 1");
  if (o.jobs < 1) throw UsageError("--jobs must be >= 1");
  if (o.reference_path_m && !(*o.reference_path_m > 0.0 && std::isfinite(*o.reference_path_m))) {
    throw UsageError("--reference-path must be a length in metres above 0");
  }
}

}  // namespace

std::vector<ExperimentMethod> experiment_methods() {
  // The paper never states its map's clamping: its entropy gains fly on ours, [0.12, 0.97],
  // and on one where free space can become certain, [0.01, 0.99] (the _c01 rows).
  const std::string uniform = "planner.class_weights=[0.2,0.2,0.2,0.2,0.2]";
  const std::string vessel = "planner.class_weights=[0.1,0.1,0.6,0.1,0.1]";
  const std::vector<std::string> c01 = {"mapping.clamp_min=0.01", "mapping.clamp_max=0.99"};
  const auto with_c01 = [&](std::vector<std::string> a) {
    a.insert(a.end(), c01.begin(), c01.end());
    return a;
  };
  return {
      {"bircher", "Bircher et al. 2016: one per unknown voxel", {"planner.gain=bircher"}},
      {"occupancy", "occupancy entropy, map clamped at [0.12, 0.97]", {"planner.gain=occupancy"}},
      {"occupancy_c01", "occupancy entropy, map clamped at [0.01, 0.99]",
       with_c01({"planner.gain=occupancy"})},
      {"semantic_uniform",
       "occupancy entropy x class-weighted semantic entropy, uniform weights, [0.12, 0.97]",
       {"planner.gain=semantic", uniform}},
      {"semantic_vessel",
       "occupancy entropy x class-weighted semantic entropy, vessel-biased weights, [0.12, 0.97]",
       {"planner.gain=semantic", vessel}},
      {"semantic_uniform_c01", "the same, uniform weights, map clamped at [0.01, 0.99]",
       with_c01({"planner.gain=semantic", uniform})},
      {"semantic_vessel_c01", "the same, vessel-biased weights, map clamped at [0.01, 0.99]",
       with_c01({"planner.gain=semantic", vessel})},
      {"frontier_uniform",
       "ours: unknown cells weighted by the class of the surface they continue, uniform weights",
       {"planner.gain=semantic_frontier", uniform}},
      {"frontier_vessel",
       "ours: unknown cells weighted by the class of the surface they continue, vessel-biased "
       "weights",
       {"planner.gain=semantic_frontier", vessel}},
  };
}

std::vector<ExperimentMethod> select_methods(std::string_view list) {
  const std::vector<ExperimentMethod> all = experiment_methods();
  std::vector<ExperimentMethod> chosen;
  for (std::string_view name : split_at_commas(list)) {
    if (name.empty()) {
      throw UsageError("--methods '" + std::string(list) +
                       "': an empty name; give a comma list of " + known_method_names());
    }
    const auto it = std::find_if(all.begin(), all.end(),
                                 [&](const ExperimentMethod& m) { return m.name == name; });
    if (it == all.end()) {
      throw UsageError("--methods: unknown method '" + std::string(name) +
                       "'; known: " + known_method_names());
    }
    if (std::any_of(chosen.begin(), chosen.end(),
                    [&](const ExperimentMethod& m) { return m.name == name; })) {
      throw UsageError("--methods: '" + std::string(name) + "' is listed twice");
    }
    chosen.push_back(*it);
  }
  return chosen;
}

std::vector<std::uint64_t> parse_seed_spec(std::string_view spec) {
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  for (std::string_view item : split_at_commas(spec)) {
    if (item.empty()) {
      throw UsageError("--seeds '" + std::string(spec) +
                       "': an empty item; expected e.g. 0-9 or 1,3,5 or 0-4,7");
    }
    // A '-' after the first character separates a range (a leading '-' is a negative seed,
    // which parse_seed rejects with its own message).
    const std::size_t dash = item.find('-', 1);
    std::uint64_t first = 0, last = 0;
    if (dash == std::string_view::npos) {
      first = last = parse_seed(item, spec);
    } else {
      first = parse_seed(trim_whitespace(item.substr(0, dash)), spec);
      last = parse_seed(trim_whitespace(item.substr(dash + 1)), spec);
      if (first > last) {
        throw UsageError("--seeds '" + std::string(spec) + "': range " + std::string(item) +
                         " runs backwards");
      }
    }
    if (last - first >= kMaxSeeds || seeds.size() + (last - first) >= kMaxSeeds) {
      throw UsageError("--seeds '" + std::string(spec) + "': more than " +
                       std::to_string(kMaxSeeds) + " seeds");
    }
    for (std::uint64_t s = first;; ++s) {
      if (!seen.insert(s).second) {
        throw UsageError("--seeds '" + std::string(spec) + "': seed " + std::to_string(s) +
                         " is listed twice");
      }
      seeds.push_back(s);
      if (s == last) break;
    }
  }
  return seeds;
}

std::vector<std::string> run_arguments(const GlobalOptions& global, const ExperimentMethod& method,
                                       std::uint64_t seed, int iterations,
                                       const fs::path& run_dir) {
  std::vector<std::string> args = {"--config", global.config_file};
  for (const std::string& a : global.assignments) {
    args.push_back("--set");
    args.push_back(a);
  }
  for (const std::string& a : method.assignments) {
    args.push_back("--set");
    args.push_back(a);
  }
  // Sequential: a seed then names one reproducible flight, so methods compare on equal terms
  // (the threaded loop's plans depend on thread timing), and --jobs runs share the cores.
  for (std::string a : {std::string("run"), std::string("--mode"), std::string("sequential"),
                        std::string("--seed"), std::to_string(seed), std::string("--iterations"),
                        std::to_string(iterations), std::string("--out"), run_dir.string()}) {
    args.push_back(std::move(a));
  }
  return args;
}

std::string shell_quote(std::string_view word) {
  std::string q = "'";
  for (char c : word) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

namespace {

fs::path this_executable() {
  std::error_code ec;
  fs::path program = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find this executable (/proc/self/exe): " + ec.message());
  return program;
}

}  // namespace

std::vector<std::string> experiment_job_commands(const GlobalOptions& global,
                                                 const ExperimentOptions& options) {
  validate(options);
  const std::vector<ExperimentMethod> methods =
      options.methods.empty() ? experiment_methods() : select_methods(options.methods);
  const std::vector<std::uint64_t> seeds = parse_seed_spec(options.seeds);
  const fs::path program =
      fs::absolute(options.program.empty() ? this_executable() : options.program);
  GlobalOptions absolute = global;
  if (!absolute.config_file.empty()) absolute.config_file = fs::absolute(global.config_file);
  std::vector<std::string> commands;
  for (const ExperimentMethod& method : methods) {
    for (std::uint64_t seed : seeds) {
      const fs::path dir = fs::absolute(run_directory(options.out, method.name, seed));
      if (!run_incomplete_reason(dir)) continue;
      std::string line =
          "mkdir -p " + shell_quote(dir.string()) + " && " + shell_quote(program.string());
      for (const std::string& a : run_arguments(absolute, method, seed, options.iterations, dir)) {
        line += ' ';
        line += shell_quote(a);
      }
      line += " > " + shell_quote((dir / "log.txt").string()) + " 2>&1";
      commands.push_back(std::move(line));
    }
  }
  return commands;
}

namespace {

// Every (method, seed) of the experiment, counted as planned; those already complete are
// counted as skipped (with a warning when they ran fewer iterations), the rest returned.
std::vector<PlannedRun> plan_runs(const std::vector<ExperimentMethod>& methods,
                                  const std::vector<std::uint64_t>& seeds,
                                  const ExperimentOptions& options, ExperimentOutcome& outcome) {
  std::vector<PlannedRun> to_run;
  for (const ExperimentMethod& method : methods) {
    for (std::uint64_t seed : seeds) {
      ++outcome.planned;
      PlannedRun run{&method, seed, run_directory(options.out, method.name, seed)};
      if (!run_incomplete_reason(run.dir)) {
        ++outcome.skipped;
        warn_if_shorter(run, options.iterations);
        continue;
      }
      to_run.push_back(std::move(run));
    }
  }
  return to_run;
}

// The process pool's view of the runs: what it starts, what each exit means for the outcome,
// and the failures the report lists.
class RunBook {
 public:
  RunBook(const std::vector<PlannedRun>& to_run, ExperimentOutcome& outcome)
      : to_run_(to_run), outcome_(outcome), started_(to_run.size()) {}

  // False for a run whose directory cannot be made (a failure) or whose method's arguments
  // were rejected by an earlier seed.
  bool should_start(std::size_t i) {
    if (rejected_methods_.count(to_run_[i].method->name) != 0) return false;
    std::error_code ec;
    fs::create_directories(to_run_[i].dir, ec);
    if (ec) {
      ++outcome_.failed;
      failures_.push_back({where(i), "could not create the run directory: " + ec.message(), true});
      spdlog::error("{} seed {}: cannot create {}: {}", to_run_[i].method->name, to_run_[i].seed,
                    to_run_[i].dir.string(), ec.message());
      return false;
    }
    return true;
  }

  void on_start(std::size_t i) {
    started_[i] = Clock::now();
    spdlog::info("started {} seed {}", to_run_[i].method->name, to_run_[i].seed);
  }

  void on_exit(std::size_t i, const ExitStatus& status) {
    ++finished_;
    const PlannedRun& run = to_run_[i];
    const fs::path log = run.dir / "log.txt";
    const std::string took = duration_text(Clock::now() - started_[i]);
    const std::optional<std::string> incomplete = run_incomplete_reason(run.dir);
    if (status.success() && !incomplete) {
      ++outcome_.completed;
      spdlog::info("[{}/{}] {} seed {} done in {}: {}", finished_, to_run_.size(), run.method->name,
                   run.seed, took, summary_text(run.dir));
      return;
    }
    if (outcome_.stopped) {
      // Interrupted by our forwarded signal: not a failure; the next call redoes it.
      spdlog::warn("{} seed {} stopped ({}) after {}", run.method->name, run.seed,
                   status.describe(), took);
      return;
    }
    ++outcome_.failed;
    std::string problem = status.success()
                              ? "exited with status 0 but is not complete: " + *incomplete
                              : "failed: " + status.describe();
    if (status.exit_code == kExitUsage && rejected_methods_.count(run.method->name) == 0) {
      // Exit status 2 is a usage or configuration error: the method's other seeds would get
      // the same arguments but for the seed, so they are not started.
      rejected_methods_[run.method->name] = run.seed;
      problem += " (a usage or configuration error: the method's remaining seeds are not run)";
    }
    spdlog::error("{} seed {} {} after {}; log: {}", run.method->name, run.seed, problem, took,
                  log.string());
    failures_.push_back({where(i), problem + "; log: " + log.string(), true});
  }

  // After the pool: the runs it never started are counted as not run; those of a method
  // whose arguments were rejected are failures too.
  void account_not_started(const std::vector<std::optional<ExitStatus>>& results) {
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (results[i]) continue;
      const bool failed_to_create =
          std::any_of(failures_.begin(), failures_.end(),
                      [&](const RunIssue& f) { return f.where.dir == to_run_[i].dir; });
      if (failed_to_create) continue;
      ++outcome_.not_run;
      const auto rejected = rejected_methods_.find(to_run_[i].method->name);
      if (rejected != rejected_methods_.end()) {
        failures_.push_back({where(i),
                             "not run: the method's arguments were rejected (see seed " +
                                 std::to_string(rejected->second) + "'s log)",
                             true});
      }
    }
  }

  [[nodiscard]] std::vector<RunIssue>& failures() { return failures_; }

 private:
  [[nodiscard]] RunLocation where(std::size_t i) const {
    return RunLocation{to_run_[i].method->name, to_run_[i].seed, to_run_[i].dir};
  }

  const std::vector<PlannedRun>& to_run_;
  ExperimentOutcome& outcome_;
  std::vector<RunIssue> failures_;
  std::map<std::string, std::uint64_t> rejected_methods_;  // method -> seed whose log says why
  std::vector<Clock::time_point> started_;
  std::size_t finished_ = 0;
};

// Writes the report of every complete run in options.out, this call's failures listed in it.
void write_experiment_outputs(const ExperimentOptions& options, std::vector<RunIssue> failures,
                              ExperimentOutcome& outcome) {
  ReportOptions report_options;
  report_options.method_order = method_order();
  report_options.reference_path_m = options.reference_path_m;
  report_options.iteration_cap = options.iterations;
  ExperimentReport report = collect_experiment({options.out}, report_options);
  for (RunIssue& f : failures) add_issue(report, std::move(f));
  write_experiment_report(options.out, report);
  outcome.report_has_failures = report.has_failures();
  std::size_t complete = 0;
  for (const MethodResult& m : report.methods) complete += m.runs.size();
  spdlog::info(
      "experiment: {} run(s) completed now, {} skipped as complete, {} failed, {} not run; the "
      "report of {} complete run(s) is in {}",
      outcome.completed, outcome.skipped, outcome.failed, outcome.not_run, complete,
      (options.out / "experiment.md").string());
}

}  // namespace

ExperimentOutcome run_experiment(const GlobalOptions& global, const ExperimentOptions& options,
                                 const std::function<bool()>& stop_requested) {
  validate(options);
  const std::vector<ExperimentMethod> methods =
      options.methods.empty() ? experiment_methods() : select_methods(options.methods);
  const std::vector<std::uint64_t> seeds = parse_seed_spec(options.seeds);
  const fs::path program = options.program.empty() ? this_executable() : options.program;

  ExperimentOutcome outcome;
  std::vector<PlannedRun> to_run = plan_runs(methods, seeds, options, outcome);
  spdlog::info(
      "experiment: {} method(s) x {} seed(s) = {} runs of {} iterations; {} already complete, {} "
      "to run, {} at a time; logs in {}/runs/<method>/seed_<S>/log.txt",
      methods.size(), seeds.size(), outcome.planned, options.iterations, outcome.skipped,
      to_run.size(), options.jobs, options.out.string());

  std::vector<ChildSpec> specs;
  for (const PlannedRun& run : to_run) {
    specs.push_back({program,
                     run_arguments(global, *run.method, run.seed, options.iterations, run.dir),
                     run.dir / "log.txt"});
  }
  RunBook book(to_run, outcome);
  ProcessPoolOptions pool;
  pool.parallel = static_cast<std::size_t>(options.jobs);
  pool.stop_requested = [&] {
    if (!outcome.stopped && stop_requested && stop_requested()) {
      outcome.stopped = true;
      spdlog::warn("stop requested: starting no more runs; asking the running ones to finish");
    }
    return outcome.stopped;
  };
  pool.should_start = [&book](std::size_t i) { return book.should_start(i); };
  pool.on_start = [&book](std::size_t i) { book.on_start(i); };
  pool.on_exit = [&book](std::size_t i, const ExitStatus& status) { book.on_exit(i, status); };
  book.account_not_started(run_process_pool(specs, pool));
  write_experiment_outputs(options, std::move(book.failures()), outcome);
  return outcome;
}

namespace {

struct MergeOptions {
  std::string out;
  std::vector<std::string> inputs;
  std::optional<double> reference_path_m;
  std::optional<int> iterations;  // the runs' cap; unset: inferred from the runs that ran out
};

void run_experiment_command(const GlobalOptions& global, const ExperimentOptions& options) {
  const StopSignal stop;
  const ExperimentOutcome outcome =
      run_experiment(global, options, [&] { return stop.requested(); });
  if (outcome.failed > 0 || outcome.report_has_failures) {
    throw Error("experiment: some runs failed or cannot be read: see " +
                (options.out / "experiment.md").string() + " and the runs' log.txt");
  }
  if (outcome.stopped) {
    throw Error("experiment stopped before all runs finished; the same command resumes it");
  }
}

void run_merge(const MergeOptions& options) {
  std::vector<fs::path> roots = {options.out};
  for (const std::string& input : options.inputs) {
    std::error_code ec;
    if (!fs::is_directory(input, ec)) throw UsageError("--input " + input + ": not a directory");
    if (!fs::is_directory(fs::path(input) / "runs", ec)) {
      spdlog::warn("--input {}: has no runs/ folder, nothing to take from it", input);
    }
    roots.emplace_back(input);
  }
  ReportOptions report_options;
  report_options.method_order = method_order();
  report_options.reference_path_m = options.reference_path_m;
  if (options.iterations) report_options.iteration_cap = *options.iterations;
  const ExperimentReport report = collect_experiment(roots, report_options);
  write_experiment_report(options.out, report);
  std::size_t complete = 0;
  for (const MethodResult& m : report.methods) complete += m.runs.size();
  spdlog::info("merged {} complete run(s) of {} method(s) ({} left out); report in {}", complete,
               report.methods.size(), report.issues.size(),
               (fs::path(options.out) / "experiment.md").string());
  if (report.has_failures()) {
    throw Error("some runs cannot be read: see " +
                (fs::path(options.out) / "experiment.md").string());
  }
}

// The same flag on the experiment and on merge, since either may write the report.
void add_reference_path_option(CLI::App& cmd, std::optional<double>& reference_path_m) {
  cmd.add_option_function<double>(
         "--reference-path", [&reference_path_m](double m) { reference_path_m = m; },
         "L*: the path length (m) at which a hand-made survey first reaches the report's vessel "
         "target; each method's median path to it is then also given as a multiple of L*")
      ->check(CLI::PositiveNumber);
}

}  // namespace

void add_experiment_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<ExperimentOptions>();
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "experiment",
      "Compare the next-best-view gains as the paper does: `semex run` once per (method, seed) "
      "as separate processes (resumable: finished runs are kept), then the report: "
      "experiment.md, CSV tables and coverage / entropy plots in --out. Global options "
      "(--config, --set) are passed on to every run");
  cmd->add_option("--out", *out, "Output directory (runs/<method>/seed_<S>/ and the report)");
  cmd->add_option("--seeds", opt->seeds, "Seeds: N-M, a,b,c or a mix (0-4,7)")
      ->capture_default_str();
  cmd->add_option("--iterations", opt->iterations, "Planning iterations per run")
      ->capture_default_str();
  cmd->add_option("--jobs", opt->jobs, "Runs at a time")->capture_default_str();
  cmd->add_option("--methods", opt->methods,
                  "Comma list of methods (default all): " + known_method_names());
  add_reference_path_option(*cmd, opt->reference_path_m);
  auto print_jobs = std::make_shared<bool>(false);
  cmd->add_flag("--print-jobs", *print_jobs,
                "Run nothing: print one self-contained sh command per (method, seed) not yet "
                "complete, for GNU parallel, a Slurm array or xargs; then `semex experiment "
                "merge --out DIR` writes the report");

  auto merge = std::make_shared<MergeOptions>();
  CLI::App* merge_cmd = cmd->add_subcommand(
      "merge",
      "Write the report from the runs under --out and every --input directory (e.g. seeds run "
      "on other machines; each has its own runs/)");
  merge_cmd->add_option("--out", merge->out, "Output directory of the report")->required();
  merge_cmd->add_option("--input", merge->inputs, "More experiment directories (repeatable)");
  add_reference_path_option(*merge_cmd, merge->reference_path_m);
  merge_cmd
      ->add_option_function<int>(
          "--iterations", [merge](int cap) { merge->iterations = cap; },
          "The iterations the runs were given: a seed that ends early without reaching a target "
          "counts as this many (default: the most iterations among the runs that ran out)")
      ->check(CLI::PositiveNumber);
  merge_cmd->callback([merge] { run_merge(*merge); });

  // CLI11 runs a subcommand's callback before its parent's: after `merge` there is nothing
  // left for `experiment` itself to do.
  cmd->callback([&global, opt, out, merge_cmd, print_jobs] {
    if (merge_cmd->parsed()) return;
    opt->out = *out;
    if (*print_jobs) {
      for (const std::string& line : experiment_job_commands(global, *opt)) {
        std::cout << line << '\n';
      }
      std::cout.flush();
      return;
    }
    run_experiment_command(global, *opt);
  });
}

}  // namespace semex::app
