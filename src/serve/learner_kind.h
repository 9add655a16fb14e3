// What a training session needs of its learner beyond the fido::Learner interface, in one place:
// building a new one of a kind for a robot, opening a --model file of any kind, the model's shape
// (to check it against the robot), learning from a given action, serialising, and the name of its
// kind. Each function dispatches on the concrete type (ControlSystem, KernelQLearner; a
// DiscreteQLearner is named, and refused as a learner to train).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fido/learner.h"
#include "fido/serve/robot.h"
#include "fido/serve/training_session.h"

namespace fido::serve {

// A model's inputs and outputs: what must match the robot it drives.
struct LearnerShape {
  std::size_t state_dims = 0;
  std::vector<double> action_min, action_max;
  // "2 sensors and 2 actions in [-1, 1] x [-1, 1]"
  std::string describe() const;
};

// The kernel learner's default configuration for the robot's sensors and action box.
KernelQLearnerConfig kernel_learner_config(const RobotSpec& robot, std::uint64_t seed);
// A new learner of `kind` for the robot's sensors and action box, seeded with `seed`, in its default
// configuration (TrainingSession adapts a kernel learner's to the live pace and --memory).
std::unique_ptr<Learner> make_learner(LearnerKind kind, const RobotSpec& robot, std::uint64_t seed);

// The name of the learner's kind as model files and the benchmark call it: "kernel", "fido" or
// "discrete".
std::string kind_name(const Learner& learner);
// The kind of a learner a session can train; throws std::invalid_argument naming `source` for
// any other (a DiscreteQLearner has no learn() for rewarding an action again).
LearnerKind trainable_kind(const Learner& learner, const std::string& source);

LearnerShape shape_of(const Learner& learner);  // of a trainable learner
// Throws std::invalid_argument naming `source` and both shapes when the model is not for `robot`.
void check_matches(const Learner& learner, const RobotSpec& robot, const std::string& source);

// fido::load_learner, then trainable_kind and check_matches: a model of either kind that fits the
// robot. Throws ModelError for a bad file, std::invalid_argument for a foreign kind or shape.
std::unique_ptr<Learner> open_model(const std::filesystem::path& file, const RobotSpec& robot);

// ControlSystem::learn / KernelQLearner::learn: `action` taken in `state` earned `reward`.
void learn(Learner& learner, std::span<const double> state, std::span<const double> action,
           double reward, std::span<const double> new_state);
// The learner's uncertainty: KernelQLearner::uncertainty() (the posterior sd at the last action
// as a share of the prior sd, in [0, 1]) or ControlSystem::uncertainty() (paper §3.2, the mean
// squared change of the wires at the last reward). Both are what stats().uncertainty holds.
double uncertainty(const Learner& learner);
// The model file's bytes, of the learner's own kind.
std::vector<std::uint8_t> to_bytes(const Learner& learner);

}  // namespace fido::serve
