#include "fido/bench/learners.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fido::bench {
namespace {

constexpr std::array kFidoAblations = {Ablation::replay, Ablation::temperature,
                                       Ablation::architecture, Ablation::spread,
                                       Ablation::adadelta};

constexpr std::array kKernelAblations = {Ablation::local,   Ablation::global,   Ablation::search,
                                         Ablation::refresh, Ablation::optimism, Ablation::forgetting,
                                         Ablation::shared,  Ablation::scale,    Ablation::hold};

// The table of kinds: one entry per LearnerKind, in the order of `--learner all`.
constexpr std::array kLearnerKinds = {
    LearnerKindInfo{LearnerKind::fido, "fido", "Fido", kFidoAblations},
    LearnerKindInfo{LearnerKind::discrete, "discrete", "discrete Q-learning", {}},
    LearnerKindInfo{LearnerKind::kernel, "kernel", "kernel Q-learning", kKernelAblations},
};

std::string valid_learner_words() {
  std::string words = "all";
  for (const auto& info : kLearnerKinds) words += ", " + std::string(info.name);
  return words + ", both";
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  return text;
}

std::string_view trainer_kind_name(nn::TrainerKind kind) {
  switch (kind) {
    case nn::TrainerKind::sgd: return "sgd";
    case nn::TrainerKind::adadelta: return "adadelta";
    case nn::TrainerKind::adam: return "adam";
  }
  return "?";
}

}  // namespace

std::span<const LearnerKindInfo> learner_kinds() { return kLearnerKinds; }

const LearnerKindInfo& kind_info(LearnerKind kind) {
  for (const auto& info : kLearnerKinds) {
    if (info.kind == kind) return info;
  }
  throw std::invalid_argument("kind_info: learner kind " +
                              std::to_string(static_cast<int>(kind)) +
                              " is not in the table of kinds");
}

std::string_view kind_name(LearnerKind kind) { return kind_info(kind).name; }

std::span<const Ablation> ablations_of(LearnerKind kind) { return kind_info(kind).ablations; }

std::span<const Ablation> all_ablations() { return ablations_of(LearnerKind::fido); }

std::vector<LearnerKind> parse_learner_kinds(std::string_view text) {
  std::vector<LearnerKind> kinds;
  auto add = [&kinds](LearnerKind kind) {
    if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) kinds.push_back(kind);
  };
  bool all = false;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string_view word =
        trim(text.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (word == "all") {
      all = true;
    } else if (word == "both") {
      add(LearnerKind::fido);
      add(LearnerKind::discrete);
    } else {
      const auto* info = std::find_if(kLearnerKinds.begin(), kLearnerKinds.end(),
                                      [word](const LearnerKindInfo& i) { return i.name == word; });
      if (info == kLearnerKinds.end()) {
        throw std::invalid_argument(
            (word.empty() ? std::string("empty learner name in '") + std::string(text) + "'"
                          : "unknown learner '" + std::string(word) + "'") +
            " (valid: " + valid_learner_words() + ", or a comma list of them)");
      }
      add(info->kind);
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (all) {
    kinds.clear();
    for (const auto& info : kLearnerKinds) kinds.push_back(info.kind);
  }
  return kinds;
}

std::string_view ablation_name(Ablation ablation) {
  switch (ablation) {
    case Ablation::none: return "";
    case Ablation::replay: return "replay";
    case Ablation::temperature: return "temperature";
    case Ablation::architecture: return "architecture";
    case Ablation::spread: return "spread";
    case Ablation::adadelta: return "adadelta";
    case Ablation::local: return "local";
    case Ablation::global: return "global";
    case Ablation::search: return "search";
    case Ablation::refresh: return "refresh";
    case Ablation::optimism: return "optimism";
    case Ablation::forgetting: return "forgetting";
    case Ablation::shared: return "shared";
    case Ablation::scale: return "scale";
    case Ablation::hold: return "hold";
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
    case Ablation::local: return "no local (squared-exponential) part";
    case Ablation::global: return "no global (polynomial x linear) part";
    case Ablation::search: return "hyperparameters fixed, no MAP search";
    case Ablation::refresh: return "targets never refreshed";
    case Ablation::optimism: return "greedy actions, no optimism";
    case Ablation::forgetting: return "no change detector";
    case Ablation::shared: return "no shared action term (w = 0)";
    case Ablation::scale: return "local scale fixed at 1 (lambda not searched)";
    case Ablation::hold: return "action length-scale never held on flat targets";
  }
  return "?";
}

std::string learner_name(const LearnerSpec& spec) {
  const std::string kind(kind_name(spec.kind));
  if (spec.ablation == Ablation::none) return kind;
  // adadelta swaps the trainer rather than switching a mechanism off.
  if (spec.ablation == Ablation::adadelta) return kind + "-adadelta";
  return kind + "-no-" + std::string(ablation_name(spec.ablation));
}

void check_spec(const LearnerSpec& spec) {
  if (spec.ablation == Ablation::none) return;
  const auto ablations = ablations_of(spec.kind);
  if (std::find(ablations.begin(), ablations.end(), spec.ablation) == ablations.end()) {
    throw std::invalid_argument("learner " + std::string(kind_name(spec.kind)) +
                                " has no ablation '" +
                                std::string(ablation_name(spec.ablation)) + "'");
  }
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
    default: break;  // another kind's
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

KernelQLearnerConfig kernel_config(const sim::TaskSpec& task, Ablation ablation, std::uint64_t seed) {
  KernelQLearnerConfig c;
  c.state_dims = task.state_dims;
  c.action_min = task.action_min;
  c.action_max = task.action_max;
  c.seed = seed;
  switch (ablation) {
    case Ablation::local: c.local_variance = 0; break;
    case Ablation::global: c.linear_weights = {0.0}; break;
    case Ablation::search: {
      // The point the search starts from: the length nearest the prior's median, the local scale
      // 1, the lower middle of every other grid.
      const auto middle = [](const auto& grid) { return grid[(grid.size() - 1) / 2]; };
      double nearest = c.state_length_scales.front();
      for (double l : c.state_length_scales) {
        if (std::abs(std::log(l / c.state_length_prior)) < std::abs(std::log(nearest / c.state_length_prior))) nearest = l;
      }
      c.state_length_scales = {nearest};
      c.action_length_scales = {middle(c.action_length_scales)};
      c.linear_weights = {middle(c.linear_weights)};
      c.noise_variances = {middle(c.noise_variances)};
      c.state_degrees = {middle(c.state_degrees)};
      c.shared_action_weights = {middle(c.shared_action_weights)};
      c.local_variance_scales = {1.0};
      break;
    }
    case Ablation::refresh: c.targets_per_reward = 0; break;
    case Ablation::optimism: c.exploration = 0; break;
    case Ablation::forgetting: c.change_window = 0; break;
    case Ablation::shared: c.shared_action_weights = {0.0}; break;
    case Ablation::scale: c.local_variance_scales = {1.0}; break;
    case Ablation::hold: c.action_length_hold_points = 0; break;
    default: break;  // none, or another kind's
  }
  return c;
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
  check_spec(spec);
  switch (spec.kind) {
    case LearnerKind::fido:
      return std::make_unique<ControlSystem>(fido_config(task, spec.ablation, seed));
    case LearnerKind::discrete:
      return std::make_unique<DiscreteQLearner>(discrete_config(task, seed));
    case LearnerKind::kernel:
      return std::make_unique<KernelQLearner>(kernel_config(task, spec.ablation, seed));
  }
  throw std::invalid_argument("make_learner: unknown learner kind");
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
