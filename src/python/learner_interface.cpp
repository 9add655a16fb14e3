// fido.Learner: the interface every learner shares (include/fido/learner.h), bound once.
#include <fido/learner.h>

#include <span>
#include <string>
#include <vector>

#include "python/bind_learner.h"

namespace fido::python {

void set_public_module(py::handle object, const char* module) {
  object.attr("__module__") = py::str(module);
}

namespace {

constexpr const char* kLearnerDoc = R"(The interface every Fido learner shares.

A robot program calls choose_action() with what its sensors read, acts, and then calls reward()
with how good that was and what the sensors read afterwards. best_action() is the greedy policy,
for running a trained model; it changes nothing. States are lists, tuples or NumPy arrays of
numbers; actions come back as NumPy arrays.

Bad calls (wrong state size, NaN or infinity, reward() with no action pending) raise ValueError
with the C++ message, and a value of the wrong type (a string) raises TypeError; either way the
learner is left unchanged.)";

void bind_stats(py::module_& m) {
  py::class_<LearnerStats> stats(m, "LearnerStats", "A snapshot of a learner's internals.");
  set_public_module(stats, "fido");
  stats
      .def_readonly("uncertainty", &LearnerStats::uncertainty,
                    "Paper §3.2: mean squared change of the wires at the last reward "
                    "(KernelQLearner: its `uncertainty`, the posterior share of the prior sigma).")
      .def_readonly("temperature", &LearnerStats::temperature,
                    "Eq. 7 exploration temperature now in use (KernelQLearner: its exploration "
                    "weight).")
      .def_readonly("hidden_neurons", &LearnerStats::hidden_neurons, "KernelQLearner: 0.")
      .def_readonly("wires", &LearnerStats::wires,
                    "ControlSystem: wires; DiscreteQLearner and KernelQLearner: 0.")
      .def_readonly("actions", &LearnerStats::actions,
                    "DiscreteQLearner: discrete actions; ControlSystem and KernelQLearner: 0.")
      .def_readonly("replay_size", &LearnerStats::replay_size,
                    "Experiences held in replay memory (KernelQLearner: the points its model "
                    "keeps).")
      .def_readonly("rewards", &LearnerStats::rewards,
                    "reward() and learn() calls applied since construction or reset().")
      .def_readonly("architecture_changes", &LearnerStats::architecture_changes,
                    "Architecture-search steps that changed the model (KernelQLearner: "
                    "hyperparameter moves).")
      .def("__repr__", [](const LearnerStats& s) {
        return py::str(
                   "LearnerStats(uncertainty={!r}, temperature={!r}, hidden_neurons={}, wires={}, "
                   "actions={}, replay_size={}, rewards={}, architecture_changes={})")
            .format(s.uncertainty, s.temperature, s.hidden_neurons, s.wires, s.actions,
                    s.replay_size, s.rewards, s.architecture_changes);
      });
}

// choose_action or best_action: `pick` on the learner, for the state converted from Python.
template <class Pick>
py::array_t<double> act(HeldLearner& self, py::handle state, Pick pick) {
  const Doubles s(state, "state");
  std::vector<double> action;
  {
    const LearnerLock lock(self);
    action = pick(self.learner(), s.span());
  }
  return to_numpy(action);
}

}  // namespace

void bind_learner_interface(py::module_& m) {
  bind_stats(m);
  py::class_<HeldLearner> cls(m, "Learner", kLearnerDoc);
  set_public_module(cls, "fido");
  cls.def(
      "choose_action",
      [](HeldLearner& self, py::handle state) {
        return act(self, state,
                   [](Learner& l, std::span<const double> s) { return l.choose_action(s); });
      },
      py::arg("state"),
      "Picks an exploring action for `state` and remembers it for the next reward(). The action "
      "lies inside the action box (or is one of the discrete actions).");
  cls.def(
      "best_action",
      [](HeldLearner& self, py::handle state) {
        return act(self, state,
                   [](Learner& l, std::span<const double> s) { return l.best_action(s); });
      },
      py::arg("state"), "The greedy action for `state`; changes nothing.");
  cls.def(
      "reward",
      [](HeldLearner& self, py::handle reward, py::handle new_state) {
        const double r = to_double(reward, "reward");
        const Doubles s(new_state, "new_state");
        run_without_gil(self, [&] { self.learner().reward(r, s.span()); });
      },
      py::arg("reward"), py::arg("new_state"),
      "Reinforces the action last returned by choose_action() with `reward` (finite, |reward| <= "
      "1e6; the training app sends -1 to 1); `new_state` is what the sensors read after the "
      "action. Runs without the GIL.");
  cls.def(
      "reset",
      [](HeldLearner& self) {
        const LearnerLock lock(self);
        self.learner().reset();
      },
      "Forgets everything learned; keeps the config.");
  cls.def(
      "stats",
      [](HeldLearner& self) {
        const LearnerLock lock(self);
        return self.learner().stats();
      },
      "A LearnerStats snapshot.");
  cls.def("__repr__", [](py::handle self) {
    auto& held = py::cast<HeldLearner&>(self);
    LearnerStats s;
    {
      const LearnerLock lock(held);
      s = held.learner().stats();
    }
    // What the learner has of these (a kernel learner has no neurons); always its memory.
    std::string shape;
    const auto add = [&shape](std::size_t n, const char* what) {
      if (n != 0) shape += std::to_string(n) + " " + what + ", ";
    };
    add(s.hidden_neurons, "hidden neurons");
    add(s.wires, "wires");
    add(s.actions, "actions");
    shape += std::to_string(s.replay_size) + " experiences in memory";
    return py::str("<fido.{} after {} rewards: {}>")
        .format(self.get_type().attr("__name__"), s.rewards, shape);
  });
}

}  // namespace fido::python
