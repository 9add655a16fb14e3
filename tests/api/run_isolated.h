// run_isolated: runs a test body in a child process, so that a hang or a crash fails that one
// test instead of taking the whole run with it. POSIX only: FIDO_TEST_CAN_FORK says whether it
// exists.
#pragma once

#include <string>

#if defined(__unix__) || defined(__APPLE__)
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <exception>
#define FIDO_TEST_CAN_FORK 1

namespace fido::testing {

// Runs `body` in a child process, so that a hang or a crash fails this test instead of taking the
// whole run with it. `body` returns "" on success or what went wrong. Returns the same, or how
// the child died.
template <class F>
inline std::string run_isolated(F body, int timeout_s) {
  std::fflush(nullptr);
  int out[2];
  if (::pipe(out) != 0) return "pipe() failed";
  const pid_t pid = ::fork();
  if (pid < 0) return "fork() failed";
  if (pid == 0) {
    ::close(out[0]);
    std::string problem;
    try {
      problem = body();
    } catch (const std::exception& e) {
      problem = std::string("threw ") + e.what();
    }
    if (::write(out[1], problem.data(), problem.size()) < 0) problem = "?";
    ::_exit(problem.empty() ? 0 : 1);
  }
  ::close(out[1]);
  // The pipe reaches end-of-file when the child exits, however it exits.
  std::string problem;
#if defined(FIDO_TEST_TIME_SCALE)  // an emulated target: limits are for native speed
  timeout_s *= FIDO_TEST_TIME_SCALE;
#endif
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd p{out[0], POLLIN, 0};
    if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) == 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
      ::close(out[0]);
      return "did not finish within " + std::to_string(timeout_s) + " s (hang)";
    }
    char buffer[512];
    const ssize_t n = ::read(out[0], buffer, sizeof buffer);
    if (n <= 0) break;
    problem.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(out[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return "crashed with signal " + std::to_string(WTERMSIG(status));
  if (WEXITSTATUS(status) != 0 && problem.empty()) {
    return "exited with " + std::to_string(WEXITSTATUS(status));
  }
  return problem;
}

}  // namespace fido::testing

#endif
