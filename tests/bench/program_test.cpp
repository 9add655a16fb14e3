// The real `fido` program (built with the simulated tasks): exit codes and help.
#include <gtest/gtest.h>

#include "bench/process.h"

namespace {

TEST(FidoProgram, BadOptionsExitTwoWithOneLineAndHelpWorks) {
  fido::cli::testing::expect_process_exit_codes(FIDO_CLI_PATH);
}

TEST(FidoProgram, ListsTheRealTasksInTheUnknownTaskMessage) {
  const auto o = fido::cli::testing::run_process(FIDO_CLI_PATH, "bench --task nosuchtask");
  EXPECT_NE(o.err.find("flash"), std::string::npos) << o.err;
}

}  // namespace
