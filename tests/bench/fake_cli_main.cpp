// The `fido` program with the fake tasks of fake_tasks.h, so that the CLI tests can run the real
// process (exit codes, streams) before and without the simulated tasks.
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "bench/fake_tasks.h"
#include "cli.h"

int main(int argc, char** argv) {
  const fido::cli::TaskRegistry tasks{fido::bench::testing::fake_task_names(),
                                      fido::bench::testing::make_fake_task, {}};
  const fido::cli::Environment env{std::cout, std::cerr, isatty(fileno(stderr)) != 0, 2, {}};
  return fido::cli::run(argc, argv, tasks, env);
}
