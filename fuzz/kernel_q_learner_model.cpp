// KernelQLearner::from_bytes on any bytes (model_target.h says what must hold).
#include "model_target.h"

FIDO_FUZZ_TARGET(kernel_q_learner_model) { return fido::fuzz::fuzz_model<fido::KernelQLearner>(data, size); }
