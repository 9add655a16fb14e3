// fido::learner_from_bytes and fido::load_learner (model_file.h): a model of any learner, by the
// kind its container records.
#include <memory>

#include "fido/control_system.h"
#include "fido/discrete_q_learner.h"
#include "fido/errors.h"
#include "fido/kernel_q_learner.h"
#include "fido/model_file.h"
#include "persist/model_format.h"

namespace fido {

std::unique_ptr<Learner> learner_from_bytes(std::span<const std::uint8_t> bytes, const std::string& source) {
  // open_frame() checks the container and names `source` in its errors; the learner's own
  // decoding then checks the payload.
  switch (persist::open_frame(bytes, source).kind) {
    case persist::ModelKind::control_system:
      return std::make_unique<ControlSystem>(ControlSystem::from_bytes(bytes));
    case persist::ModelKind::discrete_q_learner:
      return std::make_unique<DiscreteQLearner>(DiscreteQLearner::from_bytes(bytes));
    case persist::ModelKind::kernel_q_learner:
      return std::make_unique<KernelQLearner>(KernelQLearner::from_bytes(bytes, source));
  }
  throw ModelError(source + ": holds an unknown kind of model");
}

#if !defined(FIDO_NO_FILESYSTEM)
std::unique_ptr<Learner> load_learner(const std::filesystem::path& file) {
  const std::vector<std::uint8_t> bytes = persist::read_file(file);
  switch (persist::open_frame(bytes, file.string()).kind) {
    case persist::ModelKind::control_system:
      return std::make_unique<ControlSystem>(ControlSystem::load(file));
    case persist::ModelKind::discrete_q_learner:
      return std::make_unique<DiscreteQLearner>(DiscreteQLearner::load(file));
    case persist::ModelKind::kernel_q_learner:
      return std::make_unique<KernelQLearner>(KernelQLearner::from_bytes(bytes, file.string()));
  }
  throw ModelError(file.string() + ": holds an unknown kind of model");
}
#endif

}  // namespace fido
