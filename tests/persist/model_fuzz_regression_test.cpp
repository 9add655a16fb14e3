// The model fuzz targets (fuzz/control_system_model.cpp, fuzz/discrete_q_learner_model.cpp,
// fuzz/kernel_q_learner_model.cpp), built
// into the ordinary unit tests: each runs over its seed corpus (fuzz/corpus/<target>/) and over
// every input that ever failed (fuzz/regressions/<target>/), with the properties of
// fuzz/model_target.h. docs/reliability.md reports the fuzzing runs and what they found.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "support/fuzz_corpus.h"

int fido_fuzz_control_system_model(const std::uint8_t* data, std::size_t size);
int fido_fuzz_discrete_q_learner_model(const std::uint8_t* data, std::size_t size);
int fido_fuzz_kernel_q_learner_model(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;
using fido::testing::run_fuzz_corpus;

const fs::path kFuzz = FIDO_FUZZ_DIR;

TEST(ControlSystemModelFuzzTarget, HoldsOnItsSeedsAndPastFindings) {
  EXPECT_GE(run_fuzz_corpus(fido_fuzz_control_system_model, kFuzz / "corpus/control_system_model"), 4u);
  run_fuzz_corpus(fido_fuzz_control_system_model, kFuzz / "regressions/control_system_model");
}

TEST(DiscreteQLearnerModelFuzzTarget, HoldsOnItsSeedsAndPastFindings) {
  EXPECT_GE(run_fuzz_corpus(fido_fuzz_discrete_q_learner_model, kFuzz / "corpus/discrete_q_learner_model"), 4u);
  run_fuzz_corpus(fido_fuzz_discrete_q_learner_model, kFuzz / "regressions/discrete_q_learner_model");
}

TEST(KernelQLearnerModelFuzzTarget, HoldsOnItsSeedsAndPastFindings) {
  EXPECT_GE(run_fuzz_corpus(fido_fuzz_kernel_q_learner_model, kFuzz / "corpus/kernel_q_learner_model"), 3u);
  run_fuzz_corpus(fido_fuzz_kernel_q_learner_model, kFuzz / "regressions/kernel_q_learner_model");
}

// The targets see the model fixtures of every format version too, and hold on them.
TEST(ModelFuzzTargets, HoldOnTheModelFixtures) {
  const fs::path models = fs::path(FIDO_TEST_DATA_DIR) / "models";
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(models)) {
    if (entry.path().extension() != ".fido") continue;
    const auto bytes = fido::testing::read_bytes(entry.path());
    fido::testing::passes_fuzz_target(fido_fuzz_control_system_model, bytes, entry.path().string());
    fido::testing::passes_fuzz_target(fido_fuzz_discrete_q_learner_model, bytes, entry.path().string());
    fido::testing::passes_fuzz_target(fido_fuzz_kernel_q_learner_model, bytes, entry.path().string());
    ++n;
  }
  EXPECT_GE(n, 14u);
}

}  // namespace
