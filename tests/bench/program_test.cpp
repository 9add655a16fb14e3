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
  EXPECT_NE(o.err.find("ping-pong"), std::string::npos) << o.err;
}

TEST(FidoProgram, KnowsBothSuites) {
  const auto help = fido::cli::testing::run_process(FIDO_CLI_PATH, "bench --help");
  EXPECT_NE(help.out.find("simulated (flash"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("hardware (stay-still"), std::string::npos) << help.out;
  const auto bad = fido::cli::testing::run_process(FIDO_CLI_PATH, "bench --suite robots");
  EXPECT_EQ(bad.code, 2);
}

}  // namespace
