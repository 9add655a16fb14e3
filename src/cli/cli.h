// The `fido` program's command line, as a function the tests can call in-process.
//
//   fido bench [--suite NAME|all] [--task NAME...] [--learner all|NAME[,NAME...]] [--runs N]
//              [--seed S] [--cap N] [--jobs N] [--json FILE] [--plot FILE.svg] [--quick]
//              [--ablate] [--retrain]
//   fido serve [--task NAME] [--host H] [--port P] [--token T] [--model FILE] [--autosave N]
//              [--rate HZ] [--actions-per-reward K] [--autoreward] [--mode M] [--seed S] [--no-qr]
#pragma once

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "fido/bench/bench.h"
#include "serve_command.h"

namespace fido::cli {

// Exit codes.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // the command line was fine, running it failed
inline constexpr int kExitUsage = 2;    // bad command line: one line on the error stream

// `--quick` runs this many runs per task × learner instead of --runs' default. Sized so that
// `fido bench --quick` (all tasks, every learner, cap 500) ends well within 2 minutes on 2 shared
// cores: measured with the first version of the tasks, 40 runs took 6.9 s there, so 100 take
// about 17 s, leaving room for slower learners. Change it here when the tasks' cost changes.
inline constexpr std::size_t kQuickRuns = 100;

// The tasks the program can run: their names, a factory that is safe to call from several
// threads at once, and the suites --suite chooses from.
struct TaskRegistry {
  std::vector<std::string> names;  // every task --task accepts
  bench::TaskFactory make_task;
  // Named sets of tasks, in order; the first is the default suite. Empty: one suite of all names.
  std::vector<sim::TaskSuite> suites;
};

struct Environment {
  std::ostream& out;         // tables and help
  std::ostream& err;         // errors and the progress bar
  bool err_is_terminal = false;  // draw the progress bar on `err`
  std::size_t hardware_threads = 1;  // --jobs' default
  // Runs `fido serve` with its parsed options (run_serve in the real program); may throw
  // UsageError for a bad option. Empty: the command reports that this build has none.
  std::function<int(const ServeOptions&, const Environment&)> serve;
};

// A bad command line, detected after CLI11's parse; its message is one line.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Runs the program with argv[0..argc) and returns its exit code.
int run(int argc, const char* const* argv, const TaskRegistry& tasks, const Environment& env);

}  // namespace fido::cli
