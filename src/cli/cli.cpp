#include "cli.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fido/bench/live.h"
#include "fido/delayed_credit.h"
#include "fido/bench/report.h"
#include "fido/version.h"
#include "live_options.h"
#include "progress_bar.h"

namespace fido::cli {
namespace {

// The `bench` subcommand's options as typed; numbers are parsed by parse_count() so that "-5"
// or "3x" are refused rather than wrapped around.
struct BenchOptions {
  std::string suite;  // empty: the registry's first suite
  std::vector<std::string> tasks;
  std::string learner = "all";
  std::string runs = "400";
  std::string seed = "1";
  std::string cap = "500";
  std::string jobs;
  std::string json_file;
  std::string plot_file;
  bool quick = false;
  bool ablate = false;
  bool retrain = false;
  // --person live (docs/live-training.md): the simulated person who rewards late.
  std::string person = "lockstep";
  std::string rate = "10";
  std::string credit_window = "0.2,1.0";
  std::string credit_rule;  // empty: default_credit_rule's choice per learner
  std::string explore;  // empty: default_live_explorer
};

std::uint64_t parse_count(std::string_view option, const std::string& text, std::uint64_t min) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) {
    throw UsageError(std::string(option) + ": '" + text + "' is not a whole number");
  }
  if (value < min) {
    throw UsageError(std::string(option) + ": must be at least " + std::to_string(min) +
                     ", got " + text);
  }
  return value;
}

// A finite number, all of `text`.
double parse_number(std::string_view option, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(value)) {
    throw UsageError(std::string(option) + ": '" + text + "' is not a number");
  }
  return value;
}

// --person live's side of the command line.
bench::LivePersonConfig make_person(const BenchOptions& options) {
  bench::LivePersonConfig person;
  person.rate = parse_number("--rate", options.rate);
  parse_credit_window(options.credit_window, person.credit);
  if (!options.credit_rule.empty()) person.credit_rule = parse_credit_rule_option(options.credit_rule);
  if (!options.explore.empty()) person.explore = parse_explore(options.explore);
  try {
    person.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return person;
}

std::string join(const std::vector<std::string>& items, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += separator;
    out += items[i];
  }
  return out;
}

std::vector<std::string> suite_names(const TaskRegistry& registry) {
  std::vector<std::string> names;
  for (const auto& suite : registry.suites) names.push_back(suite.name);
  return names;
}

// The tasks of --suite: one suite by name, or "all" of them; every task when the registry has no
// suites. An empty name is the first suite.
std::vector<std::string> suite_tasks(const std::string& name, const TaskRegistry& registry) {
  if (registry.suites.empty() || name == "all") return registry.names;
  for (const auto& suite : registry.suites) {
    if (suite.name == name || name.empty()) return suite.tasks;
  }
  throw UsageError("--suite: unknown suite '" + name + "' (valid: " +
                   join(suite_names(registry), ", ") + ", all)");
}

// No --task, or "all" anywhere in it, means every task of the suite; otherwise the names in
// order, without repeats, from any suite.
std::vector<std::string> resolve_tasks(const std::vector<std::string>& requested,
                                       const std::string& suite, const TaskRegistry& registry) {
  if (requested.empty() ||
      std::find(requested.begin(), requested.end(), "all") != requested.end()) {
    return suite_tasks(suite, registry);
  }
  std::vector<std::string> tasks;
  for (const auto& name : requested) {
    if (std::find(registry.names.begin(), registry.names.end(), name) == registry.names.end()) {
      throw UsageError("--task: unknown task '" + name + "' (valid: " + join(registry.names, ", ") +
                       ", all)");
    }
    if (std::find(tasks.begin(), tasks.end(), name) == tasks.end()) tasks.push_back(name);
  }
  return tasks;
}

// The kinds of --learner, each plain; then, with --ablate, every ablation of each of them.
std::vector<bench::LearnerSpec> resolve_learners(const BenchOptions& options) {
  std::vector<bench::LearnerKind> kinds;
  const bool live = options.person == "live";
  try {
    // The live person teaches through learn(), which only the continuous learners have.
    kinds = bench::parse_learner_kinds(live && options.learner == "all" ? "fido,kernel"
                                                                         : options.learner);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--learner: ") + e.what());
  }
  if (live && std::find(kinds.begin(), kinds.end(), bench::LearnerKind::discrete) != kinds.end()) {
    throw UsageError("--learner: discrete has no learn(); --person live runs fido and kernel");
  }
  std::vector<bench::LearnerSpec> learners;
  for (bench::LearnerKind kind : kinds) learners.push_back({kind});
  if (options.ablate) {
    for (bench::LearnerKind kind : kinds) {
      for (bench::Ablation a : bench::ablations_of(kind)) learners.push_back({kind, a});
    }
  }
  return learners;
}

// "fido, discrete": --learner's kind names.
std::string learner_kind_names() {
  std::vector<std::string> names;
  for (const auto& info : bench::learner_kinds()) names.emplace_back(info.name);
  return join(names, ", ");
}

// --credit-rule's choices (fido::all_credit_rules), and as a sentence: "full, ... or mixture".
std::vector<std::string> credit_rule_names() {
  std::vector<std::string> names;
  for (CreditRule rule : all_credit_rules()) names.emplace_back(credit_rule_name(rule));
  return names;
}
std::string credit_rule_list() {
  std::vector<std::string> names = credit_rule_names();
  const std::string last = names.back();
  names.pop_back();
  return join(names, ", ") + " or " + last;
}

// Refuses an output file whose folder does not exist before spending minutes on the runs.
void check_output_path(std::string_view option, const std::string& file) {
  if (file.empty()) return;
  const std::filesystem::path parent = std::filesystem::path(file).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
    throw UsageError(std::string(option) + ": folder '" + parent.string() + "' does not exist");
  }
}

// Throws std::runtime_error naming the file when it cannot be written.
void write_file(const std::string& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file);
}

bench::BenchConfig make_config(const BenchOptions& options, const CLI::Option& runs_option,
                               const TaskRegistry& registry, const Environment& env) {
  bench::BenchConfig config;
  config.tasks = resolve_tasks(options.tasks, options.suite, registry);
  config.learners = resolve_learners(options);
  config.runs = parse_count("--runs", options.runs, 1);
  if (options.quick && runs_option.count() == 0) config.runs = kQuickRuns;
  config.base_seed = parse_count("--seed", options.seed, 0);
  config.cap = parse_count("--cap", options.cap, 1);
  config.jobs = options.jobs.empty() ? std::max<std::size_t>(1, env.hardware_threads)
                                     : parse_count("--jobs", options.jobs, 1);
  config.make_task = registry.make_task;
  config.retrain = options.retrain;
  check_output_path("--json", options.json_file);
  check_output_path("--plot", options.plot_file);
  return config;
}

// Runs `run(progress)` with a progress bar on a terminal's stderr, prints `report(result)` and the
// wall time, and returns the result: what every bench mode does around its runs.
template <class Run, class Report>
auto run_timed(const bench::BenchConfig& config, const Environment& env, Run run, Report report) {
  const auto start = std::chrono::steady_clock::now();
  std::optional<ProgressBar> bar;
  if (env.err_is_terminal) bar.emplace(env.err);
  const bench::ProgressCallback progress = [&bar](std::size_t done, std::size_t total) {
    if (bar) bar->update(done, total);
  };
  decltype(run(progress)) result;
  try {
    result = run(progress);
  } catch (...) {
    if (bar) bar->finish();
    throw;
  }
  if (bar) bar->finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  env.out << report(result);
  std::ostringstream timing;
  timing.precision(1);
  timing << std::fixed << "\nWall time " << seconds << " s on " << config.jobs << " thread"
         << (config.jobs == 1 ? "" : "s") << ".\n";
  env.out << timing.str() << std::flush;
  return result;
}

int run_bench_command(const bench::BenchConfig& config, const BenchOptions& options,
                      const Environment& env) {
  const bench::BenchResult result = run_timed(
      config, env, [&](const bench::ProgressCallback& p) { return bench::run_bench(config, p); },
      [](const bench::BenchResult& r) { return bench::report_text(r); });
  if (!options.json_file.empty()) write_file(options.json_file, bench::bench_json(result));
  if (!options.plot_file.empty()) {
    write_file(options.plot_file, bench::learning_curves_svg(result));
  }
  return kExitOk;
}

int run_live_bench_command(const bench::BenchConfig& config, const BenchOptions& options,
                           const Environment& env) {
  if (config.retrain) throw UsageError("--retrain: not with --person live");
  if (!options.plot_file.empty()) throw UsageError("--plot: not with --person live");
  const bench::LivePersonConfig person = make_person(options);
  const bench::LiveBenchResult result = run_timed(
      config, env,
      [&](const bench::ProgressCallback& p) { return bench::run_live_bench(config, person, p); },
      [](const bench::LiveBenchResult& r) { return bench::live_report_text(r); });
  if (!options.json_file.empty()) write_file(options.json_file, bench::live_bench_json(result));
  return kExitOk;
}

// CLI11's messages are one line already; make sure of it.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

}  // namespace

int run(int argc, const char* const* argv, const TaskRegistry& registry, const Environment& env) {
  CLI::App app{"Fido: a universal robot control system trained by reinforcement.", "fido"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::to_string(kVersionMajor) + "." +
                                        std::to_string(kVersionMinor) + "." +
                                        std::to_string(kVersionPatch));

  BenchOptions options;
  CLI::App* bench_app = app.add_subcommand(
      "bench",
      "Run the benchmark of docs/benchmark.md: every task x learner, many seeded runs.");
  const std::vector<std::string> suites = suite_names(registry);
  if (!suites.empty()) {
    std::string suite_help = "Which suite of tasks to run: ";
    for (const auto& suite : registry.suites) {
      suite_help += suite.name + " (" + join(suite.tasks, ", ") + "); ";
    }
    std::vector<std::string> choices = suites;
    choices.push_back("all");
    bench_app->add_option("--suite", options.suite, suite_help + "or all. Default: " + suites[0])
        ->check(CLI::IsMember(choices))
        ->type_name("NAME");
  }
  bench_app->add_option("--task", options.tasks,
                        "Task to run, of any suite; repeat it or give a comma list. Default: "
                        "every task of the suite; 'all': the same")
      ->delimiter(',')
      ->type_name("NAME");
  bench_app->add_option("--learner", options.learner,
                        "Which learners to run: all, one of " + learner_kind_names() +
                            ", or a comma list of them ('both': fido,discrete)")
      ->type_name("NAME[,NAME...]")
      ->capture_default_str();
  CLI::Option* runs_option =
      bench_app->add_option("--runs", options.runs, "Runs per task and learner")
          ->type_name("N")
          ->capture_default_str();
  bench_app->add_option("--seed", options.seed, "Base seed: run r uses seed + r")
      ->type_name("S")
      ->capture_default_str();
  bench_app->add_option("--cap", options.cap, "Reward iterations before a run counts as unsolved")
      ->type_name("N")
      ->capture_default_str();
  bench_app->add_option("--jobs", options.jobs,
                        "Worker threads. Default: hardware threads (" +
                            std::to_string(std::max<std::size_t>(1, env.hardware_threads)) + ")")
      ->type_name("N");
  bench_app->add_option("--json", options.json_file, "Write the results as JSON to FILE")
      ->type_name("FILE");
  bench_app->add_option("--plot", options.plot_file,
                        "Write the learning curves as an SVG image to FILE")
      ->type_name("FILE.svg");
  bench_app->add_flag("--quick", options.quick,
                      "Fewer runs (" + std::to_string(kQuickRuns) +
                          " per task and learner unless --runs is given)");
  bench_app->add_flag("--ablate", options.ablate,
                      "Also run each ablation of every learner run (Fido with one mechanism "
                      "switched off), in an ablation table");
  bench_app->add_flag("--retrain", options.retrain,
                      "Also measure retraining: after each run's first solve, mirror the task's "
                      "actions and count the rewards to solve it again, beside a fresh learner");
  bench_app->add_option("--person", options.person,
                        "Who gives the rewards: lockstep (the protocol: the learner waits for each "
                        "one) or live (acts at --rate without waiting; a reward every 1 +- 0.3 s for "
                        "the action 0.3-0.9 s before, through DelayedCredit; fido and kernel only; "
                        "lockstep's figures beside)")
      ->check(CLI::IsMember({"lockstep", "live"}))
      ->capture_default_str();
  bench_app->add_option("--rate", options.rate, "--person live: control steps per second")
      ->type_name("HZ")
      ->capture_default_str();
  bench_app->add_option("--credit-window", options.credit_window,
                        "--person live: the learner credits a reward to the actions in force MIN "
                        "to MAX seconds before it")
      ->type_name("MIN,MAX")
      ->capture_default_str();
  bench_app->add_option("--credit-rule", options.credit_rule,
                        "--person live: how a transition's credit weight enters its learn(): " +
                            credit_rule_list() +
                            " (include/fido/delayed_credit.h). Default: relative for fido, scaled for kernel. mixture "
                            "(kernel: which action a reward rates, by EM) gives a new kernel learner 384 points of memory")
      ->check(CLI::IsMember(credit_rule_names()))
      ->type_name("RULE");
  bench_app->add_option("--explore", options.explore,
                        "--person live: how the learner explores: every (choose_action at every "
                        "step), or hold, offset, repeat with one exploring choice per HOLD seconds "
                        "(include/fido/live_explorer.h). Default: offset for fido (HOLD: the "
                        "credit window's length), every for kernel")
      ->type_name("MODE[:HOLD]");

  ServeOptions serve;
  CLI::App* serve_app = app.add_subcommand(
      "serve", "Serve the training app: a person trains the robot (real or simulated) from a "
               "browser.");
  serve_app->add_option("--robot", serve.robot,
                        "The robot: sim (the built-in simulator), exec:COMMAND (a program speaking "
                        "the robot protocol on stdin/stdout, run by /bin/sh -c), "
                        "serial:DEVICE[,baud=N] or tcp:HOST:PORT (docs/robot-protocol.md)")
      ->type_name("ROBOT")
      ->capture_default_str();
  serve_app->add_option("--robot-timeout", serve.robot_timeout_ms,
                        "Milliseconds a real robot may take to answer an action before it is a "
                        "fault")
      ->check(CLI::Range(1, 60000))
      ->type_name("MS")
      ->capture_default_str();
  serve_app->add_option("--sensor-tolerance", serve.sensor_tolerance,
                        "A real robot's reading at most this share of its sensor's declared range "
                        "outside it is clamped into the range (and counted in the status); farther "
                        "out it is a fault")
      ->check(CLI::Range(0.0, 1.0))
      ->type_name("F")
      ->capture_default_str();
  serve_app->add_option("--task", serve.task,
                        "The simulator's task (" + join(registry.names, ", ") + ")")
      ->type_name("NAME")
      ->capture_default_str();
  serve_app->add_option("--host", serve.host, "Address to listen on; 0.0.0.0 for every interface")
      ->capture_default_str();
  serve_app->add_option("--port", serve.port, "Port; 0 picks a free one")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  serve_app->add_option("--token", serve.token,
                        "Access token, at least 16 characters (default: $FIDO_TOKEN, else a random "
                        "one)")
      ->type_name("TOKEN");
  serve_app->add_option("--model", serve.model,
                        "Model file: loaded at start if it exists, saved on changes and at exit")
      ->type_name("FILE");
  serve_app->add_option("--learner", serve.learner,
                        "Learner of a new model: kernel (default; needs far fewer rewards on the "
                        "benchmark) or fido (the paper's). A --model file runs as the kind that "
                        "wrote it")
      ->check(CLI::IsMember({"kernel", "fido"}))
      ->type_name("KIND");
  serve_app->add_option("--autosave", serve.autosave, "Save every N rewards (0: only on events)")
      ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{1000000}))
      ->type_name("N")
      ->capture_default_str();
  serve_app->add_option("--rate", serve.rate, "Control steps per second")
      ->check(CLI::Range(0.01, 1000.0))
      ->type_name("HZ")
      ->capture_default_str();
  serve_app->add_option("--actions-per-reward", serve.actions_per_reward,
                        "Train mode waits for a reward after K actions. Default: what the task "
                        "asks (drive-to-point: 4), else 1")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1000}))
      ->type_name("K");
  serve_app->add_flag("--autoreward", serve.autoreward,
                      "The task's taskmaster gives the rewards (a hands-free demo)");
  serve_app->add_option("--mode", serve.mode, "Mode at start")
      ->check(CLI::IsMember({"train", "run", "paused"}))
      ->capture_default_str();
  serve_app->add_option("--pace", serve.pace,
                        "lockstep: train mode waits for a reward after each K actions (the "
                        "paper's); live: the robot keeps acting at --rate and each reward is "
                        "credited to the actions of a moment before it (docs/live-training.md)")
      ->check(CLI::IsMember({"lockstep", "live"}))
      ->capture_default_str();
  serve_app->add_option("--credit-window", serve.credit_window,
                        "--pace live: a reward is credited to the actions taken MIN to MAX "
                        "seconds before it")
      ->type_name("MIN,MAX")
      ->capture_default_str();
  serve_app->add_option("--explore", serve.explore,
                        "--pace live: how the learner explores: every (choose_action at every "
                        "step), or hold, offset, repeat with one exploring choice per HOLD seconds "
                        "(include/fido/live_explorer.h). Default: offset for fido (HOLD: the "
                        "credit window's length), every for kernel")
      ->type_name("MODE[:HOLD]");
  serve_app->add_option("--credit-rule", serve.credit_rule,
                        "--pace live: how a transition's credit weight enters its learn(): " +
                            credit_rule_list() +
                            " (include/fido/delayed_credit.h). Default: relative for fido, scaled for kernel. mixture "
                            "(kernel: which action a reward rates, by EM) gives a new kernel learner 384 points of memory")
      ->check(CLI::IsMember(credit_rule_names()))
      ->type_name("RULE");
  serve_app->add_option("--memory", serve.memory,
                        "Points a new kernel learner keeps, 8 to 1024 (a reward costs memory^2). "
                        "Default: 128, or 384 under --credit-rule mixture at --pace live. A --model "
                        "file keeps its own")
      ->type_name("N");
  serve_app->add_option("--seed", serve.seed, "Seed of a new model and of the simulator")
      ->capture_default_str();
  serve_app->add_flag("--no-qr", serve.quiet_qr, "Do not print the QR code");

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    return app.exit(e, env.out, env.err);
  } catch (const CLI::ParseError& e) {
    const std::string command = bench_app->parsed()   ? "fido bench"
                                : serve_app->parsed() ? "fido serve"
                                                      : "fido";
    env.err << command << ": error: " << one_line(e.what()) << " (see " << command
            << " --help)\n";
    return kExitUsage;
  }

  if (serve_app->parsed()) {
    try {
      if (!env.serve) throw std::runtime_error("this build of fido has no serve command");
      return env.serve(serve, env);
    } catch (const UsageError& e) {
      env.err << "fido serve: error: " << one_line(e.what()) << " (see fido serve --help)\n";
      return kExitUsage;
    } catch (const std::exception& e) {
      env.err << "fido serve: failed: " << one_line(e.what()) << '\n';
      return kExitFailure;
    }
  }

  try {
    const bench::BenchConfig config = make_config(options, *runs_option, registry, env);
    if (options.person == "live") return run_live_bench_command(config, options, env);
    return run_bench_command(config, options, env);
  } catch (const UsageError& e) {
    env.err << "fido bench: error: " << one_line(e.what()) << " (see fido bench --help)\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    env.err << "fido bench: failed: " << one_line(e.what()) << '\n';
    return kExitFailure;
  }
}

}  // namespace fido::cli
