// Runs `fido serve` as a child process for tests: waits for its start-up line, gives its port and
// token, and sends it signals (POSIX only).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace fido::serve::testing {

class ServerProcess {
 public:
  // Starts `binary serve args...` with stdout and stderr in files under `dir`, and, when given, the
  // file-size limit (RLIMIT_FSIZE, bytes) that stands in for a full disk.
  ServerProcess(const std::string& binary, const std::vector<std::string>& args,
                const std::filesystem::path& dir, std::optional<rlim_t> file_size_limit = {})
      : out_(dir / "serve.out"), err_(dir / "serve.err") {
    std::vector<std::string> argv_text = {binary, "serve"};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    // Emptied here, before the child starts, so that nothing reads a previous run's start-up line.
    std::ofstream(out_, std::ios::trunc);
    std::ofstream(err_, std::ios::trunc);
    // Between fork and exec the child calls only async-signal-safe functions.
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("cannot start " + binary);
    if (pid_ == 0) {
      if (file_size_limit) {
        const rlimit limit{*file_size_limit, *file_size_limit};
        if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(126);
      }
      ::dup2(::open("/dev/null", O_RDONLY), 0);
      ::dup2(::open(out_.c_str(), O_WRONLY), 1);
      ::dup2(::open(err_.c_str(), O_WRONLY), 2);
      ::execve(binary.c_str(), argv.data(), environ);
      ::_exit(127);
    }
  }
  ~ServerProcess() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }

  // Waits (up to 10 s) for the start-up line "fido serve: http://HOST:PORT/?token=TOKEN".
  // Returns false if the process exited or the line never came.
  bool wait_until_listening() {
    const std::regex line(R"(fido serve: http://[^:/]+:(\d+)/\?token=(\S+))");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < deadline) {
      std::smatch m;
      const std::string text = out();
      if (std::regex_search(text, m, line)) {
        port_ = std::stoi(m[1]);
        token_ = m[2];
        return true;
      }
      if (exited()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  int port() const { return port_; }
  const std::string& token() const { return token_; }
  void signal(int number) { ::kill(pid_, number); }
  // Waits up to `timeout` for the exit; returns the exit code, or nullopt (killed by a signal or
  // still running).
  std::optional<int> wait_for_exit(std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (exited()) return exit_code_;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return std::nullopt;
  }
  std::string out() const { return slurp(out_); }
  std::string err() const { return slurp(err_); }

 private:
  bool exited() {
    if (exit_code_ || reaped_) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      reaped_ = true;
      if (WIFEXITED(status)) exit_code_ = WEXITSTATUS(status);
      return true;
    }
    return false;
  }
  static std::string slurp(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  std::filesystem::path out_, err_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  std::optional<int> exit_code_;
  int port_ = 0;
  std::string token_;
};

}  // namespace fido::serve::testing
