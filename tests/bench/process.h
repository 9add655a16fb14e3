// Runs a `fido` binary as a process and checks its exit codes (POSIX only).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fido::cli::testing {

struct ProcessOutcome {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `binary args` through the shell with stdin from /dev/null; returns the exit code and both
// streams.
inline ProcessOutcome run_process(const std::string& binary, const std::string& args) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() /
                       ("fido_process_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path out = dir / "out.txt", err = dir / "err.txt";
#if defined(FIDO_TEST_EMULATOR)
  const std::string emulator = FIDO_TEST_EMULATOR;  // e.g. "qemu-arm -cpu arm1176 "
#else
  const std::string emulator;
#endif
  const std::string command =
      emulator + "'" + binary + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(command.c_str());
  ProcessOutcome o;
  o.code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = slurp(out);
  o.err = slurp(err);
  fs::remove_all(dir);
  return o;
}

inline bool is_one_line(const std::string& text) {
  return !text.empty() && text.back() == '\n' && text.find('\n') == text.size() - 1;
}

// Bad command lines exit 2 with one line on stderr and nothing on stdout; help exits 0.
inline void expect_process_exit_codes(const std::string& binary) {
  for (const char* args : {"bench --bogus", "bench --runs 0", "bench --runs -5",
                           "bench --learner x", "bench --task nosuchtask", "nosuch", ""}) {
    const ProcessOutcome o = run_process(binary, args);
    EXPECT_EQ(o.code, 2) << binary << " " << args;
    EXPECT_TRUE(is_one_line(o.err)) << binary << " " << args << " -> [" << o.err << "]";
    EXPECT_TRUE(o.out.empty()) << binary << " " << args;
  }
  const ProcessOutcome top = run_process(binary, "--help");
  EXPECT_EQ(top.code, 0);
  EXPECT_NE(top.out.find("bench"), std::string::npos);
  const ProcessOutcome bench = run_process(binary, "bench --help");
  EXPECT_EQ(bench.code, 0);
  EXPECT_NE(bench.out.find("--runs"), std::string::npos);
}

}  // namespace fido::cli::testing
