#include "fido/bench/learners.h"

#include <array>
#include <sstream>
#include <stdexcept>

namespace fido::bench {
namespace {

constexpr std::array kAblations = {Ablation::replay, Ablation::temperature, Ablation::architecture,
                                   Ablation::spread, Ablation::adadelta};

std::string_view trainer_kind_name(nn::TrainerKind kind) {
  switch (kind) {
    case nn::TrainerKind::sgd: return "sgd";
    case nn::TrainerKind::adadelta: return "adadelta";
    case nn::TrainerKind::adam: return "adam";
  }
  return "?";
}

}  // namespace

std::span<const Ablation> all_ablations() { return kAblations; }

std::string_view ablation_name(Ablation ablation) {
  switch (ablation) {
    case Ablation::none: return "";
    case Ablation::replay: return "replay";
    case Ablation::temperature: return "temperature";
    case Ablation::architecture: return "architecture";
    case Ablation::spread: return "spread";
    case Ablation::adadelta: return "adadelta";
  }
  return "?";
}

std::string_view ablation_description(Ablation ablation) {
  switch (ablation) {
    case Ablation::none: return "default configuration";
    case Ablation::replay: return "no experience replay";
    case Ablation::temperature: return "fixed temperature";
    case Ablation::architecture: return "no architecture search";
    case Ablation::spread: return "wires start at the centre";
    case Ablation::adadelta: return "Adadelta (paper) instead of Adam";
  }
  return "?";
}

std::string learner_name(const LearnerSpec& spec) {
  if (spec.kind == LearnerKind::discrete) return "discrete";
  if (spec.ablation == Ablation::none) return "fido";
  if (spec.ablation == Ablation::adadelta) return "fido-adadelta";
  return "fido-no-" + std::string(ablation_name(spec.ablation));
}

ControlSystemConfig fido_config(const sim::TaskSpec& task, Ablation ablation, std::uint64_t seed) {
  ControlSystemConfig config;
  config.state_dims = task.state_dims;
  config.action_min = task.action_min;
  config.action_max = task.action_max;
  config.seed = seed;
  switch (ablation) {
    case Ablation::none: break;
    case Ablation::replay: config.experience_replay = false; break;
    case Ablation::temperature: config.adaptive_temperature = false; break;
    case Ablation::architecture: config.architecture_search = false; break;
    case Ablation::spread: config.spread_initial_wires = false; break;
    case Ablation::adadelta: {
      nn::TrainerConfig trainer;
      trainer.kind = nn::TrainerKind::adadelta;
      trainer.learning_rate = 1.0;
      config.trainer = trainer;
      break;
    }
  }
  return config;
}

DiscreteQLearnerConfig discrete_config(const sim::TaskSpec& task, std::uint64_t seed) {
  DiscreteQLearnerConfig config;
  config.state_dims = task.state_dims;
  config.actions = action_grid(task.action_min, task.action_max, kDiscreteLevels);
  config.seed = seed;
  return config;
}

std::unique_ptr<Learner> make_learner(const LearnerSpec& spec, const sim::TaskSpec& task,
                                      std::uint64_t seed) {
  if (spec.kind == LearnerKind::discrete) {
    if (spec.ablation != Ablation::none) {
      throw std::invalid_argument("make_learner: ablations apply to fido only, not discrete");
    }
    return std::make_unique<DiscreteQLearner>(discrete_config(task, seed));
  }
  return std::make_unique<ControlSystem>(fido_config(task, spec.ablation, seed));
}

std::string discrete_settings_text() {
  const DiscreteQLearnerConfig c;
  std::ostringstream out;
  out << "discrete: " << kDiscreteLevels << " levels per action dimension; hidden layers {";
  for (std::size_t i = 0; i < c.hidden_layers.size(); ++i) {
    out << (i ? ", " : "") << c.hidden_layers[i];
  }
  out << "}; trainer " << trainer_kind_name(c.trainer.kind) << " " << c.trainer.learning_rate
      << "; alpha " << c.learning_rate << ", gamma " << c.discount << ", " << c.network_steps
      << " network steps; ";
  if (c.exploration == Exploration::boltzmann) {
    out << "Boltzmann T " << c.temperature;
  } else {
    out << "epsilon-greedy " << c.epsilon;
  }
  if (c.experience_replay) {
    out << "; replay " << c.replays_per_reward << " per reward of " << c.replay_capacity;
  } else {
    out << "; no replay";
  }
  return out.str();
}

}  // namespace fido::bench
