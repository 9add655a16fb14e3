// The state behind fido::ControlSystem (internal).
#pragma once

#include <cstdint>

#include "fido/control_system.h"
#include "rl/wire_fit/action_selection.h"
#include "rl/wire_fit/architecture_search.h"
#include "rl/replay_memory.h"
#include "rl/wire_fit/wire_fit_q.h"

namespace fido {

struct ControlSystem::Impl {
  explicit Impl(ControlSystemConfig config);

  // Everything that a model file restores --------------------------------------------------
  ControlSystemConfig config;
  Rng rng;
  rl::WireFitQ model;
  rl::ReplayMemory replay;
  rl::ArchitectureSearch search;
  double uncertainty = 1.0;  // §3.2; starts high so that a new learner explores
  double temperature = 1.0;
  std::uint64_t rewards = 0;
  std::uint64_t architecture_changes = 0;
  bool pending = false;  // choose_action() called, reward() not yet
  Vector pending_state;
  Vector pending_action;  // normalised

  // Derived from the config --------------------------------------------------------------------
  // a = centre + a_n · half_width, both computed as max/2 ± min/2 so that no finite box overflows.
  std::vector<double> action_centre, action_half_width;
  rl::CandidateConfig candidates;
  rl::SpsaSettings spsa;

  // Scratch ------------------------------------------------------------------------------------
  rl::BoltzmannSelector selector;
  Vector state_buffer, next_state_buffer;
  Vector experience_state, experience_action;  // learn()'s copies of its arguments
  mutable nn::Network::Workspace query_workspace;
  mutable Vector query_state, query_action;

  void refresh_temperature();
  std::vector<double> denormalise(const Vector& action) const;
  // Copies and checks a state; throws std::invalid_argument without changing anything.
  void load_state(std::span<const double> state, Vector& into, const char* what) const;
  // Checks an action (size, finite), clamps it into the box and normalises it into `into`.
  void load_action(std::span<const double> action, Vector& into) const;
  // One reward's learning (Eq. 3-6, replay, architecture steps) from an experience whose next
  // state is in next_state_buffer.
  void learn_from(const Vector& state, const Vector& action, Scalar reward);
  // SPSA (Eq. 8-9) and pruning (Eq. 10) once; true when the shape changed.
  bool architecture_step();
  std::size_t replays_for_uncertainty() const;
  void replay_experiences();
};

}  // namespace fido
