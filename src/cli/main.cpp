// The `fido` program: see cli.h.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <thread>

#include "cli.h"
#include "fido/sim/task.h"

int main(int argc, char** argv) {
  const fido::cli::TaskRegistry tasks{
      fido::sim::task_names(), [](std::string_view name) { return fido::sim::make_task(name); },
      fido::sim::task_suites()};
#if defined(FIDO_HAVE_SERVE)
  const auto serve = fido::cli::run_serve;
#else
  const std::function<int(const fido::cli::ServeOptions&, const fido::cli::Environment&)> serve;
#endif
  const fido::cli::Environment env{std::cout, std::cerr, isatty(fileno(stderr)) != 0,
                                   std::thread::hardware_concurrency(), serve};
  return fido::cli::run(argc, argv, tasks, env);
}
