// The learners the benchmark compares (BENCHMARK.md, "Comparison learners"), built from a task's
// spec and a run's seed, plus the ablations that switch one of Fido's mechanisms off.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "fido/control_system.h"
#include "fido/discrete_q_learner.h"
#include "fido/learner.h"
#include "fido/sim/task.h"

namespace fido::bench {

enum class LearnerKind { fido, discrete };

// One mechanism of Fido's default configuration, switched off (or, for adadelta, swapped for the
// paper's trainer).
enum class Ablation {
  none,
  replay,        // experience_replay = false
  temperature,   // adaptive_temperature = false (the fixed temperature instead)
  architecture,  // architecture_search = false
  spread,        // spread_initial_wires = false
  adadelta,      // trainer = Adadelta with learning rate 1 (the paper's), instead of Adam
};

// Every ablation other than none, in table order.
std::span<const Ablation> all_ablations();
// "replay", "temperature", ...; "" for none.
std::string_view ablation_name(Ablation ablation);
// A few words for tables: "no experience replay", ...
std::string_view ablation_description(Ablation ablation);

struct LearnerSpec {
  LearnerKind kind = LearnerKind::fido;
  Ablation ablation = Ablation::none;  // fido only

  friend bool operator==(const LearnerSpec&, const LearnerSpec&) = default;
};

// The name in tables and JSON: "fido", "discrete", "fido-no-replay", "fido-no-temperature",
// "fido-no-architecture", "fido-no-spread", "fido-adadelta".
std::string learner_name(const LearnerSpec& spec);

// Levels per action dimension of the discrete learner's action grid.
inline constexpr std::size_t kDiscreteLevels = 5;

// Fido's default config for the task's state size and action box, with `seed` and the ablation.
ControlSystemConfig fido_config(const sim::TaskSpec& task, Ablation ablation, std::uint64_t seed);
// The discrete baseline's config: action_grid(box, kDiscreteLevels), defaults otherwise.
DiscreteQLearnerConfig discrete_config(const sim::TaskSpec& task, std::uint64_t seed);

// A fresh learner for one run. Throws std::invalid_argument for a discrete learner with an
// ablation, or when the task's spec is not a valid learner config.
std::unique_ptr<Learner> make_learner(const LearnerSpec& spec, const sim::TaskSpec& task,
                                      std::uint64_t seed);

// One line describing the discrete learner's settings (they are printed with the results).
std::string discrete_settings_text();

}  // namespace fido::bench
