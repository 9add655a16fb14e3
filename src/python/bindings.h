// The parts of the Python extension `fido._fido`, each bound by its own function (src/python).
#pragma once

#include <pybind11/pybind11.h>

namespace fido::python {

namespace py = pybind11;

// fido.Learner, fido.LearnerStats, fido.ControlSystem, fido.DiscreteQLearner, fido.KernelQLearner,
// fido.action_grid, fido.load_learner, fido.learner_from_bytes.
void bind_learners(py::module_& m);
// fido.DelayedCredit.
void bind_delayed_credit(py::module_& m);
// fido.sim: Task, make_task, task_names (into the extension's submodule `_sim`).
void bind_sim(py::module_& sim);

}  // namespace fido::python
