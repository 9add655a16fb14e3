// The learners the benchmark compares (docs/benchmark.md, "Comparison learners"), built from a
// task's spec and a run's seed, plus the ablations that switch one mechanism of a learner off.
//
// Adding a learner kind takes three lines: a value in LearnerKind, a case in make_learner(), and
// an entry in the table of kinds in learners.cpp (its name, title and ablations). Everything else
// (the CLI's --learner, the tables, the JSON) reads that table.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fido/control_system.h"
#include "fido/discrete_q_learner.h"
#include "fido/kernel_q_learner.h"
#include "fido/learner.h"
#include "fido/sim/task.h"

namespace fido::bench {

enum class LearnerKind { fido, discrete, kernel };

// The paper's "industry standard" (its Table 2): every other kind is compared with it.
inline constexpr LearnerKind kBaselineKind = LearnerKind::discrete;

// One mechanism of a learner's default configuration, switched off (or, for adadelta, swapped for
// the paper's trainer). Each belongs to one kind (ablations_of).
enum class Ablation {
  none,
  replay,        // experience_replay = false
  temperature,   // adaptive_temperature = false (the fixed temperature instead)
  architecture,  // architecture_search = false
  spread,        // spread_initial_wires = false
  adadelta,      // trainer = Adadelta with learning rate 1 (the paper's), instead of Adam
  // The kernel learner's (kernel_config):
  local,       // local_variance = 0: no squared-exponential part
  global,      // linear_weights = {0}: no polynomial x linear part
  search,      // every hyperparameter fixed at the search's starting point
  refresh,     // targets_per_reward = 0: a target stays as computed when its point came
  optimism,    // exploration = 0: greedy actions
  forgetting,  // change_window = 0: no change detector
  shared,      // shared_action_weights = {0}: no action response shared by every state
  scale,       // local_variance_scales = {1}: the local part's scale lambda fixed, not searched
  hold,        // action_length_hold_points = 0: the action length-scale searched even on flat data
};

// One row of the table of kinds.
struct LearnerKindInfo {
  LearnerKind kind;
  std::string_view name;   // "fido": --learner's word, and the start of learner_name()
  std::string_view title;  // "Fido": in table headings
  std::span<const Ablation> ablations;  // its ablations, in table order; empty: none
};

// Every kind, in the order of `--learner all` and of the tables.
std::span<const LearnerKindInfo> learner_kinds();
// The kind's row. Throws std::invalid_argument for a value not in the table.
const LearnerKindInfo& kind_info(LearnerKind kind);
// "fido", "discrete", "kernel".
std::string_view kind_name(LearnerKind kind);
// The ablations of a kind, in table order (fido: replay, temperature, architecture, spread,
// adadelta; discrete: none).
std::span<const Ablation> ablations_of(LearnerKind kind);
// Fido's ablations (ablations_of(LearnerKind::fido)); kept for existing callers.
std::span<const Ablation> all_ablations();

// Parses --learner's value: "all" (every kind), one kind's name, or a comma-separated list of
// them ("fido,discrete"); "both" means fido,discrete (for old scripts). Repeats are dropped, the
// order is kept, and "all" anywhere means every kind. Throws std::invalid_argument naming the bad
// word and listing the valid ones for an unknown or empty name.
std::vector<LearnerKind> parse_learner_kinds(std::string_view text);

// "replay", "temperature", ...; "" for none.
std::string_view ablation_name(Ablation ablation);
// A few words for tables: "no experience replay", ...
std::string_view ablation_description(Ablation ablation);

struct LearnerSpec {
  LearnerKind kind = LearnerKind::fido;
  Ablation ablation = Ablation::none;  // one of ablations_of(kind), or none

  friend bool operator==(const LearnerSpec&, const LearnerSpec&) = default;
};

// The name in tables and JSON: the kind's name ("fido", "discrete"), and for an ablation
// "<kind>-no-<ablation>" ("fido-no-replay", "fido-no-temperature", "fido-no-architecture",
// "fido-no-spread"), or "fido-adadelta" for the trainer swap.
std::string learner_name(const LearnerSpec& spec);

// Throws std::invalid_argument unless spec.ablation is none or one of ablations_of(spec.kind).
void check_spec(const LearnerSpec& spec);

// Levels per action dimension of the discrete learner's action grid.
inline constexpr std::size_t kDiscreteLevels = 5;

// Fido's default config for the task's state size and action box, with `seed` and the ablation.
ControlSystemConfig fido_config(const sim::TaskSpec& task, Ablation ablation, std::uint64_t seed);
// The kernel learner's default config for the task, with `seed` and the ablation.
KernelQLearnerConfig kernel_config(const sim::TaskSpec& task, Ablation ablation, std::uint64_t seed);
// The discrete baseline's config: action_grid(box, kDiscreteLevels), defaults otherwise.
DiscreteQLearnerConfig discrete_config(const sim::TaskSpec& task, std::uint64_t seed);

// A fresh learner for one run. Throws std::invalid_argument for an ablation its kind does not
// have (check_spec), or when the task's spec is not a valid learner config.
std::unique_ptr<Learner> make_learner(const LearnerSpec& spec, const sim::TaskSpec& task,
                                      std::uint64_t seed);

// One line describing the discrete learner's settings (they are printed with the results).
std::string discrete_settings_text();

}  // namespace fido::bench
