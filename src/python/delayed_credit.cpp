// fido.DelayedCredit (include/fido/delayed_credit.h): credit for late rewards.
#include <fido/control_system.h>
#include <fido/delayed_credit.h>
#include <fido/kernel_q_learner.h>

#include <pybind11/stl.h>

#include <mutex>
#include <string>
#include <thread>

#include "python/bind_learner.h"
#include "python/bindings.h"

namespace fido::python {
namespace {

constexpr const char* kDoc = R"(Credit for rewards that come late: a robot that acts without waiting
records each transition with its action's time; a reward given at time t is credited to the
transitions whose action was in force during [t - window_max, t - window_min] (seconds), weighted
by the share of that window each covered (TAMER's uniform delay), through the learner's learn().

    credit = fido.DelayedCredit(window_min=0.2, window_max=1.0)
    credit.record(t0, state, action, next_state)     # each control step
    reached = credit.reward(now, 0.8, learner)       # a ControlSystem, a KernelQLearner or
                                                     # a callable(state, action, reward, next_state)

Keywords: window_min (0.2), window_max (1.0), capacity (512), rule ('relative'; or 'full',
'scaled', 'most_likely', 'responsible', 'responsibility': the last two weigh by the
KernelQLearner's model). Bad input (time going backwards, NaN, wrong sizes, a bad window) raises
ValueError and changes nothing.)";

struct PyCredit {
  explicit PyCredit(DelayedCreditConfig config) : credit(config) {}
  DelayedCredit credit;
  std::mutex mutex;
  std::thread::id owner;  // the thread inside reward(), to refuse a call from its callback
};

// Holds the credit's mutex for a scope, waiting without the GIL.
class CreditLock {
 public:
  explicit CreditLock(PyCredit& c) : credit_(c), lock_(c.mutex, std::try_to_lock) {
    if (!lock_.owns_lock()) {
      if (c.owner == std::this_thread::get_id()) {
        throw py::value_error("DelayedCredit: called from its own learn callback");
      }
      const py::gil_scoped_release release;
      lock_.lock();
    }
    credit_.owner = std::this_thread::get_id();
  }
  ~CreditLock() { credit_.owner = std::thread::id(); }

 private:
  PyCredit& credit_;
  std::unique_lock<std::mutex> lock_;
};

DelayedCreditConfig config_from(double window_min, double window_max, std::size_t capacity,
                                const std::string& rule) {
  DelayedCreditConfig config;
  config.window_min = window_min;
  config.window_max = window_max;
  config.capacity = capacity;
  config.rule = parse_credit_rule(rule);
  return config;
}

std::size_t reward_with(PyCredit& self, double time, double reward, py::object learner) {
  if (py::isinstance<Held<ControlSystem>>(learner) || py::isinstance<Held<KernelQLearner>>(learner)) {
    auto& held = learner.cast<HeldLearner&>();
    const CreditLock lock(self);
    std::size_t reached = 0;
    run_without_gil(held, [&] {
      if (auto* fido = dynamic_cast<Held<ControlSystem>*>(&held)) {
        reached = self.credit.reward(time, reward, fido->value);
      } else {
        reached = self.credit.reward(time, reward, dynamic_cast<Held<KernelQLearner>&>(held).value);
      }
    });
    return reached;
  }
  if (py::isinstance<HeldLearner>(learner)) {
    throw py::value_error(
        "DelayedCredit.reward: this learner has no learn() (use a ControlSystem or a "
        "KernelQLearner)");
  }
  if (!PyCallable_Check(learner.ptr())) {
    throw py::type_error(
        "DelayedCredit.reward: learner must be a ControlSystem, a KernelQLearner or a callable");
  }
  const CreditLock lock(self);
  return self.credit.reward(time, reward,
                            [&learner](std::span<const double> s, std::span<const double> a,
                                       double r, std::span<const double> n) {
                              learner(to_numpy(s), to_numpy(a), r, to_numpy(n));
                            });
}

}  // namespace

void bind_delayed_credit(py::module_& m) {
  m.def(
      "default_credit_rule",
      [](py::object learner) -> std::string {
        if (!py::isinstance<HeldLearner>(learner)) {
          throw py::type_error("default_credit_rule: learner must be a fido learner");
        }
        return std::string(credit_rule_name(default_credit_rule(learner.cast<HeldLearner&>().learner())));
      },
      py::arg("learner"),
      "The credit rule measured best for this learner at the live pace (docs/live-training.md): "
      "pass it as DelayedCredit(rule=...).");
  py::class_<PyCredit> cls(m, "DelayedCredit", kDoc);
  set_public_module(cls, "fido");
  cls.def(py::init([](double window_min, double window_max, std::size_t capacity,
                      const std::string& rule) {
            return std::make_unique<PyCredit>(config_from(window_min, window_max, capacity, rule));
          }),
          py::kw_only(), py::arg("window_min") = 0.2, py::arg("window_max") = 1.0,
          py::arg("capacity") = 512, py::arg("rule") = "relative",
          "Raises ValueError for window_min < 0, window_max <= window_min, a non-finite window, "
          "capacity 0 or an unknown rule.");
  cls.def(
      "record",
      [](PyCredit& self, double time, py::handle state, py::handle action, py::handle next_state) {
        const Doubles s(state, "state"), a(action, "action"), n(next_state, "next_state");
        const CreditLock lock(self);
        self.credit.record(time, s.span(), a.span(), n.span());
      },
      py::arg("time"), py::arg("state"), py::arg("action"), py::arg("next_state"),
      "At `time` (seconds, non-decreasing) the robot in `state` took `action` and then read "
      "`next_state`.");
  cls.def("reward", &reward_with, py::arg("time"), py::arg("reward"), py::arg("learner"),
          "Credits `reward`, given at `time`, to the transitions in the window through `learner` "
          "(a ControlSystem, a KernelQLearner, or a callable(state, action, reward, next_state)); "
          "returns how many it reached.");
  cls.def(
      "last_credited_times",
      [](PyCredit& self) {
        const CreditLock lock(self);
        return self.credit.last_credited_times();
      },
      "The action times of the transitions the last reward() reached, oldest first.");
  cls.def(
      "last_credited_weights",
      [](PyCredit& self) {
        const CreditLock lock(self);
        return self.credit.last_credited_weights();
      },
      "Their credit weights (the share of the window each covered).");
  cls.def(
      "size",
      [](PyCredit& self) {
        const CreditLock lock(self);
        return self.credit.size();
      },
      "Transitions kept.");
  cls.def(
      "clear",
      [](PyCredit& self) {
        const CreditLock lock(self);
        self.credit.clear();
      },
      "Forgets every transition and the last reward; keeps the config.");
  cls.def_property_readonly(
      "config",
      [](PyCredit& self) {
        const CreditLock lock(self);
        const DelayedCreditConfig& c = self.credit.config();
        py::dict d;
        d["window_min"] = c.window_min;
        d["window_max"] = c.window_max;
        d["capacity"] = c.capacity;
        d["rule"] = std::string(credit_rule_name(c.rule));
        return d;
      },
      "The config as a dict of keywords.");
}

}  // namespace fido::python
