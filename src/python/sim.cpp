// fido.sim: the headless simulator's benchmark tasks, enough to train a learner on one from Python
// (include/fido/sim/task.h).
#include <fido/sim/task.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <memory>
#include <string>

#include "python/bind_learner.h"
#include "python/bindings.h"

namespace fido::python {

void bind_sim(py::module_& sim) {
  sim.doc() =
      "The headless robot simulator's benchmark tasks: flash, float, drive, line, noisy-line, and "
      "the paper's hardware tasks (fido.sim.task_names() lists them all).";
  py::class_<sim::Task> task(
      sim, "Task", R"(A benchmark task: a simulated world, its reward, and its solved predicate.

The benchmark protocol, in Python:

    task = fido.sim.make_task("drive")
    # a task with a pretraining_task() first trains the learner on that one, the same way
    task.reset(seed)
    learner = fido.ControlSystem(state_dims=task.state_dims, action_min=task.action_min,
                                 action_max=task.action_max, seed=seed)
    for iteration in range(1, cap + 1):
        for _ in range(task.actions_per_reward):
            action = learner.choose_action(task.observe())
            reward = task.step(action)  # restarts the trial itself when it ends
        learner.reward(reward, task.observe())
        if task.solved(learner):
            break

A task is deterministic from its seed. It is not thread-safe.)");
  set_public_module(task, "fido.sim");
  task.def_property_readonly("name", [](const sim::Task& t) { return t.spec().name; })
      .def_property_readonly(
          "state_dims", [](const sim::Task& t) { return t.spec().state_dims; },
          "Sensor values per observation.")
      .def_property_readonly(
          "action_min", [](const sim::Task& t) { return to_numpy(t.spec().action_min); },
          "The action box's lower corner.")
      .def_property_readonly(
          "action_max", [](const sim::Task& t) { return to_numpy(t.spec().action_max); },
          "The action box's upper corner.")
      .def_property_readonly(
          "actions_per_reward", [](const sim::Task& t) { return t.spec().actions_per_reward; },
          "Actions per reward iteration: the protocol rewards only the last of them (4 for "
          "drive-to-point, else 1).")
      .def_property_readonly("trials_completed", &sim::Task::trials_completed,
                             "Trials completed since reset().")
      .def(
          "reset", [](sim::Task& t, py::handle seed) { t.reset(to_unsigned(seed, "seed")); },
          py::arg("seed"), "Starts a new run; the world's random placements are drawn from `seed`.")
      .def(
          "pretraining_task", [](const sim::Task& t) { return t.pretraining_task(); },
          "The task to train the learner on first (a fresh Task), or None: limping-line-following "
          "starts from a learner trained on line-following on the same robot.")
      .def(
          "observe", [](const sim::Task& t) { return to_numpy(t.observe()); },
          "The learner's input now: a NumPy array of state_dims values.")
      .def(
          "step",
          [](sim::Task& t, py::handle action) {
            const Doubles a(action, "action");
            return t.step(a.span());
          },
          py::arg("action"),
          "Applies `action` (clamped into the box) for one step and returns its reward. When the "
          "trial ends, a new placement starts.")
      .def(
          "solved",
          [](const sim::Task& t, HeldLearner& learner) {
            const LearnerLock lock(learner);
            return t.solved(learner.learner());
          },
          py::arg("learner"),
          "The task's solved predicate (docs/benchmark.md) on the learner's greedy policy; changes "
          "neither.")
      .def("__repr__",
           [](const sim::Task& t) { return "<fido.sim.Task '" + t.spec().name + "'>"; });

  sim.def(
      "make_task", [](const std::string& name) { return sim::make_task(name); }, py::arg("name"),
      "A new task by name, one of task_names(): 'flash', 'float', 'drive', 'line', 'noisy-line' "
      "and the hardware tasks ('stay-still', 'fetch', ...). Raises ValueError for another name.");
  sim.def("task_names", &sim::task_names, "The names make_task() accepts.");
  set_public_module(sim.attr("make_task"), "fido.sim");
  set_public_module(sim.attr("task_names"), "fido.sim");
}

}  // namespace fido::python
