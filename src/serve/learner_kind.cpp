#include "learner_kind.h"

#include <sstream>
#include <stdexcept>

#include "fido/control_system.h"
#include "fido/discrete_q_learner.h"
#include "fido/kernel_q_learner.h"
#include "fido/model_file.h"

namespace fido::serve {

std::string_view to_string(LearnerKind kind) {
  switch (kind) {
    case LearnerKind::kernel: return "kernel";
    case LearnerKind::fido: return "fido";
  }
  return "kernel";
}

std::optional<LearnerKind> parse_learner_kind(std::string_view text) {
  if (text == "kernel") return LearnerKind::kernel;
  if (text == "fido") return LearnerKind::fido;
  return std::nullopt;
}

namespace {

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::string plural(std::size_t n, const char* one) {
  return std::to_string(n) + " " + one + (n == 1 ? "" : "s");
}

}  // namespace

std::string LearnerShape::describe() const {
  std::string text = plural(state_dims, "sensor") + " and " + plural(action_min.size(), "action");
  if (action_min.empty()) return text;
  text += " in ";
  for (std::size_t d = 0; d < action_min.size(); ++d) {
    if (d != 0) text += " x ";
    text += "[" + number(action_min[d]) + ", " + number(action_max[d]) + "]";
  }
  return text;
}

KernelQLearnerConfig kernel_learner_config(const RobotSpec& robot, std::uint64_t seed) {
  KernelQLearnerConfig c;
  c.state_dims = robot.sensor_dims;
  c.action_min = robot.action_min;
  c.action_max = robot.action_max;
  c.seed = seed;
  return c;
}

std::unique_ptr<Learner> make_learner(LearnerKind kind, const RobotSpec& robot, std::uint64_t seed) {
  switch (kind) {
    case LearnerKind::fido: {
      ControlSystemConfig c;
      c.state_dims = robot.sensor_dims;
      c.action_min = robot.action_min;
      c.action_max = robot.action_max;
      c.seed = seed;
      return std::make_unique<ControlSystem>(std::move(c));
    }
    case LearnerKind::kernel: return std::make_unique<KernelQLearner>(kernel_learner_config(robot, seed));
  }
  throw std::invalid_argument("unknown learner kind");
}

std::string kind_name(const Learner& learner) {
  if (dynamic_cast<const KernelQLearner*>(&learner)) return "kernel";
  if (dynamic_cast<const ControlSystem*>(&learner)) return "fido";
  if (dynamic_cast<const DiscreteQLearner*>(&learner)) return "discrete";
  return "unknown";
}

LearnerKind trainable_kind(const Learner& learner, const std::string& source) {
  if (dynamic_cast<const KernelQLearner*>(&learner)) return LearnerKind::kernel;
  if (dynamic_cast<const ControlSystem*>(&learner)) return LearnerKind::fido;
  throw std::invalid_argument(source + ": the model is a " + kind_name(learner) +
                              " learner; fido serve trains kernel and fido models only");
}

LearnerShape shape_of(const Learner& learner) {
  if (const auto* k = dynamic_cast<const KernelQLearner*>(&learner)) {
    return {k->config().state_dims, k->config().action_min, k->config().action_max};
  }
  if (const auto* c = dynamic_cast<const ControlSystem*>(&learner)) {
    return {c->config().state_dims, c->config().action_min, c->config().action_max};
  }
  throw std::invalid_argument("shape_of: a " + kind_name(learner) + " learner is not trainable here");
}

void check_matches(const Learner& learner, const RobotSpec& robot, const std::string& source) {
  const LearnerShape model = shape_of(learner);
  const LearnerShape wanted{robot.sensor_dims, robot.action_min, robot.action_max};
  if (model.state_dims != wanted.state_dims || model.action_min != wanted.action_min ||
      model.action_max != wanted.action_max) {
    throw std::invalid_argument(source + ": the model (" + kind_name(learner) + ") is for " +
                                model.describe() + "; this robot has " + wanted.describe() +
                                "; the file was left as it is");
  }
}

std::unique_ptr<Learner> open_model(const std::filesystem::path& file, const RobotSpec& robot) {
  std::unique_ptr<Learner> learner = load_learner(file);
  trainable_kind(*learner, file.string());
  check_matches(*learner, robot, file.string());
  return learner;
}

void learn(Learner& learner, std::span<const double> state, std::span<const double> action,
           double reward, std::span<const double> new_state) {
  if (auto* k = dynamic_cast<KernelQLearner*>(&learner)) return k->learn(state, action, reward, new_state);
  if (auto* c = dynamic_cast<ControlSystem*>(&learner)) return c->learn(state, action, reward, new_state);
  throw std::invalid_argument("learn: a " + kind_name(learner) + " learner is not trainable here");
}

double uncertainty(const Learner& learner) {
  if (const auto* k = dynamic_cast<const KernelQLearner*>(&learner)) return k->uncertainty();
  if (const auto* c = dynamic_cast<const ControlSystem*>(&learner)) return c->uncertainty();
  return learner.stats().uncertainty;
}

std::vector<std::uint8_t> to_bytes(const Learner& learner) {
  if (const auto* k = dynamic_cast<const KernelQLearner*>(&learner)) return k->to_bytes();
  if (const auto* c = dynamic_cast<const ControlSystem*>(&learner)) return c->to_bytes();
  if (const auto* d = dynamic_cast<const DiscreteQLearner*>(&learner)) return d->to_bytes();
  throw std::invalid_argument("to_bytes: an unknown kind of learner");
}

}  // namespace fido::serve
