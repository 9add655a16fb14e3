// The `fido` command line: in-process through fido::cli::run() with fake tasks, and as a real
// process (the fake-task build, and the real `fido` when it is built) for exit codes.
#include "cli.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bench/fake_tasks.h"
#include "bench/process.h"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string out, err;
};

Outcome run_cli(std::vector<std::string> args,
                std::vector<fido::sim::TaskSuite> suites = {}) {
  args.insert(args.begin(), "fido");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const fido::cli::TaskRegistry tasks{fido::bench::testing::fake_task_names(),
                                      fido::bench::testing::make_fake_task, std::move(suites)};
  const fido::cli::Environment env{out, err, false, 2, {}};
  Outcome o;
  o.code = fido::cli::run(static_cast<int>(argv.size()), argv.data(), tasks, env);
  o.out = out.str();
  o.err = err.str();
  return o;
}

using fido::cli::testing::is_one_line;

fs::path temp_dir() {
  const fs::path dir = fs::temp_directory_path() /
                       ("fido_cli_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(dir);
  return dir;
}

std::string read_file(const fs::path& file) { return fido::cli::testing::slurp(file); }

TEST(Cli, BadOptionsExitTwoWithOneLineOnStderr) {
  const std::vector<std::vector<std::string>> bad = {
      {},                                   // no subcommand
      {"frobnicate"},                       // unknown subcommand
      {"bench", "--bogus"},                 // unknown option
      {"bench", "--runs"},                  // missing value
      {"bench", "--runs", "0"},             // out of range
      {"bench", "--runs=-5"},               // negative
      {"bench", "--runs", "abc"},           // not a number
      {"bench", "--cap", "0"},
      {"bench", "--jobs", "0"},
      {"bench", "--seed", "1.5"},
      {"bench", "--learner", "genius"},
      {"bench", "--learner", "fido,genius"},
      {"bench", "--learner", "fido,"},
      {"bench", "--task", "nosuchtask"},
      {"bench", "--task", "copy,nosuchtask"},
      {"bench", "--task", "copy", "--json", "/nonexistent-dir-fido/x.json"},
      // The live person's options (live_options.h).
      {"bench", "--task", "copy", "--person", "live", "--credit-window", "1.0,0.2"},
      {"bench", "--task", "copy", "--person", "live", "--credit-window", "0.2"},
      {"bench", "--task", "copy", "--person", "live", "--credit-window", "0.2,x"},
      {"bench", "--task", "copy", "--person", "live", "--credit-rule", "guess"},
      {"bench", "--task", "copy", "--person", "live", "--explore", "wander"},
      {"bench", "--task", "copy", "--person", "live", "--explore", "hold:0"},
      {"bench", "--task", "copy", "--person", "live", "--explore", "offset:"},
      {"bench", "--task", "copy", "--person", "live", "--explore", "every:0.5"},
  };
  for (const auto& args : bad) {
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    const Outcome o = run_cli(args);
    EXPECT_EQ(o.code, fido::cli::kExitUsage) << joined;
    EXPECT_TRUE(is_one_line(o.err)) << joined << "-> [" << o.err << "]";
    EXPECT_TRUE(o.out.empty()) << joined;
  }
}

TEST(Cli, UnknownTaskMessageListsTheValidOnes) {
  const Outcome o = run_cli({"bench", "--task", "nosuchtask"});
  EXPECT_NE(o.err.find("nosuchtask"), std::string::npos);
  EXPECT_NE(o.err.find("copy, scripted"), std::string::npos);
}

TEST(Cli, HelpWorksForTheProgramAndTheSubcommand) {
  const Outcome top = run_cli({"--help"});
  EXPECT_EQ(top.code, 0);
  EXPECT_NE(top.out.find("bench"), std::string::npos);
  const Outcome bench = run_cli({"bench", "--help"});
  EXPECT_EQ(bench.code, 0);
  for (const char* option : {"--task", "--learner", "--runs", "--seed", "--cap", "--jobs",
                             "--json", "--plot", "--quick", "--ablate", "--retrain"}) {
    EXPECT_NE(bench.out.find(option), std::string::npos) << option;
  }
}

TEST(Cli, BenchPrintsTablesAndWritesJsonAndPlot) {
  const fs::path dir = temp_dir();
  const Outcome o =
      run_cli({"bench", "--task", "scripted", "--task", "copy", "--runs", "6", "--cap", "12",
               "--seed", "5", "--jobs", "2", "--json", (dir / "r.json").string(), "--plot",
               (dir / "r.svg").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(o.err.empty()) << o.err;  // no progress bar when stderr is not a terminal
  EXPECT_NE(o.out.find("Table 1: fido"), std::string::npos);
  EXPECT_NE(o.out.find("Table 1: discrete"), std::string::npos);
  EXPECT_NE(o.out.find("Table 1: kernel"), std::string::npos);
  EXPECT_NE(o.out.find("Table 2"), std::string::npos);
  const auto doc = nlohmann::json::parse(read_file(dir / "r.json"));
  EXPECT_EQ(doc.at("runs"), 6);
  EXPECT_EQ(doc.at("cap"), 12);
  EXPECT_EQ(doc.at("base_seed"), 5);
  ASSERT_EQ(doc.at("results").size(), 6u);  // 2 tasks x 3 learners
  EXPECT_EQ(doc.at("results")[0].at("task"), "scripted");
  const std::string svg = read_file(dir / "r.svg");
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Cli, QuickUsesFewerRunsUnlessRunsIsGiven) {
  const fs::path dir = temp_dir();
  const std::string json = (dir / "q.json").string();
  ASSERT_EQ(run_cli({"bench", "--task", "scripted", "--learner", "fido", "--cap", "3", "--quick",
                     "--json", json})
                .code,
            0);
  EXPECT_EQ(nlohmann::json::parse(read_file(json)).at("runs"), fido::cli::kQuickRuns);
  ASSERT_EQ(run_cli({"bench", "--task", "scripted", "--learner", "fido", "--cap", "3", "--quick",
                     "--runs", "3", "--json", json})
                .code,
            0);
  EXPECT_EQ(nlohmann::json::parse(read_file(json)).at("runs"), 3);
  fs::remove_all(dir);
}

TEST(Cli, AblateAddsOneFidoRunSetPerAblation) {
  const fs::path dir = temp_dir();
  const std::string json = (dir / "a.json").string();
  const Outcome o = run_cli({"bench", "--task", "all", "--learner", "fido", "--runs", "2",
                             "--cap", "3", "--ablate", "--json", json});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("Ablations"), std::string::npos);
  const auto doc = nlohmann::json::parse(read_file(json));
  EXPECT_EQ(doc.at("results").size(), 2u * 6u);  // 2 tasks × (fido + 5 ablations)
  fs::remove_all(dir);
}

// The learners a command line runs, from its JSON, in order.
std::vector<std::string> learners_run(const std::vector<std::string>& args) {
  const fs::path dir = temp_dir();
  std::vector<std::string> all = {"bench", "--task", "scripted", "--runs", "2", "--cap", "3",
                                  "--json", (dir / "l.json").string()};
  all.insert(all.end(), args.begin(), args.end());
  const Outcome o = run_cli(all);
  EXPECT_EQ(o.code, 0) << o.err;
  std::vector<std::string> learners;
  if (o.code == 0) {
    const auto doc = nlohmann::json::parse(read_file(dir / "l.json"));
    for (const auto& r : doc.at("results")) learners.push_back(r.at("learner"));
  }
  fs::remove_all(dir);
  return learners;
}

TEST(Cli, LearnerTakesAllOneNameAListOrBoth) {
  using Names = std::vector<std::string>;
  EXPECT_EQ(learners_run({}), (Names{"fido", "discrete", "kernel"}));  // the default is all
  EXPECT_EQ(learners_run({"--learner", "all"}), (Names{"fido", "discrete", "kernel"}));
  EXPECT_EQ(learners_run({"--learner", "kernel"}), Names{"kernel"});
  EXPECT_EQ(learners_run({"--learner", "discrete"}), Names{"discrete"});
  EXPECT_EQ(learners_run({"--learner", "discrete,fido"}), (Names{"discrete", "fido"}));
  EXPECT_EQ(learners_run({"--learner", "both"}), (Names{"fido", "discrete"}));
  // --ablate adds the ablations of the kinds run, and discrete has none.
  EXPECT_EQ(learners_run({"--learner", "discrete", "--ablate"}), Names{"discrete"});
  EXPECT_EQ(learners_run({"--learner", "discrete,fido", "--ablate"}).size(), 7u);
  EXPECT_EQ(learners_run({"--learner", "kernel", "--ablate"}),
            (Names{"kernel", "kernel-no-local", "kernel-no-global", "kernel-no-search", "kernel-no-refresh",
                   "kernel-no-optimism", "kernel-no-forgetting", "kernel-no-shared", "kernel-no-scale",
                   "kernel-no-hold"}));
}

TEST(Cli, AnUnknownLearnerIsNamedWithTheValidOnes) {
  const Outcome o = run_cli({"bench", "--learner", "fido,genius"});
  EXPECT_EQ(o.code, fido::cli::kExitUsage);
  EXPECT_NE(o.err.find("--learner: unknown learner 'genius'"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("valid: all, fido, discrete, kernel, both"), std::string::npos) << o.err;
}

TEST(Cli, RetrainAddsTheRetrainingTableAndJson) {
  const fs::path dir = temp_dir();
  const std::string json = (dir / "r.json").string();
  const Outcome o = run_cli({"bench", "--task", "scripted", "--runs", "3", "--cap", "10",
                             "--retrain", "--json", json});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("Retraining"), std::string::npos) << o.out;
  const auto doc = nlohmann::json::parse(read_file(json));
  ASSERT_EQ(doc.at("retraining").size(), 3u);  // scripted × {fido, discrete, kernel}
  EXPECT_EQ(doc.at("retraining")[0].at("learner"), "fido");
  EXPECT_EQ(doc.at("retraining")[1].at("learner"), "discrete");
  EXPECT_EQ(doc.at("retraining")[2].at("learner"), "kernel");
  const Outcome plain = run_cli({"bench", "--task", "scripted", "--runs", "3", "--cap", "10"});
  EXPECT_EQ(plain.out.find("Retraining"), std::string::npos);
  fs::remove_all(dir);
}

// Two one-task suites over the fake tasks.
const std::vector<fido::sim::TaskSuite> kSuites = {{"first", {"copy"}}, {"second", {"scripted"}}};

std::vector<std::string> tasks_run(const std::vector<std::string>& args) {
  const fs::path dir = temp_dir();
  std::vector<std::string> all = args;
  for (const char* a : {"--learner", "fido", "--runs", "2", "--cap", "3", "--json"}) {
    all.push_back(a);
  }
  all.push_back((dir / "s.json").string());
  const Outcome o = run_cli(all, kSuites);
  EXPECT_EQ(o.code, 0) << o.err;
  std::vector<std::string> tasks;
  if (o.code == 0) {
    const auto doc = nlohmann::json::parse(read_file(dir / "s.json"));
    for (const auto& r : doc.at("results")) {
      tasks.push_back(r.at("task"));
    }
  }
  fs::remove_all(dir);
  return tasks;
}

TEST(Cli, SuiteChoosesTheTasksAndTheFirstIsTheDefault) {
  using Names = std::vector<std::string>;
  EXPECT_EQ(tasks_run({"bench"}), Names{"copy"});
  EXPECT_EQ(tasks_run({"bench", "--suite", "second"}), Names{"scripted"});
  EXPECT_EQ(tasks_run({"bench", "--suite", "all"}), (Names{"copy", "scripted"}));
  EXPECT_EQ(tasks_run({"bench", "--suite", "second", "--task", "all"}), Names{"scripted"});
  // --task takes a task of any suite.
  EXPECT_EQ(tasks_run({"bench", "--task", "scripted"}), Names{"scripted"});
  const Outcome bad = run_cli({"bench", "--suite", "third"}, kSuites);
  EXPECT_EQ(bad.code, fido::cli::kExitUsage);
  EXPECT_TRUE(is_one_line(bad.err)) << bad.err;
  const Outcome help = run_cli({"bench", "--help"}, kSuites);
  EXPECT_NE(help.out.find("--suite"), std::string::npos);
  EXPECT_NE(help.out.find("second (scripted)"), std::string::npos);
}

#if defined(__unix__) || defined(__APPLE__)
TEST(CliProcess, FakeTaskBuildExitsTwoOnBadOptions) {
  fido::cli::testing::expect_process_exit_codes(FIDO_CLI_FAKE_PATH);
  const auto ok =
      fido::cli::testing::run_process(FIDO_CLI_FAKE_PATH, "bench --task scripted --runs 2 --cap 3");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(ok.out.find("Table 2"), std::string::npos);
}
#endif

}  // namespace
