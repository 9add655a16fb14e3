// fido.Learner, fido.ControlSystem, fido.DiscreteQLearner, fido.KernelQLearner, fido.action_grid,
// and fido.load_learner / fido.learner_from_bytes (model files of any learner).
#include <fido/control_system.h>
#include <fido/delayed_credit.h>
#include <fido/discrete_q_learner.h>
#include <fido/errors.h>
#include <fido/kernel_q_learner.h>
#include <fido/model_file.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <deque>
#include <vector>

#include "python/bind_learner.h"
#include "python/bindings.h"

namespace fido::python {
namespace {

ConfigFields<ControlSystemConfig> control_system_fields() {
  using C = ControlSystemConfig;
  return {
      FIDO_REQUIRED_FIELD(state_dims),
      FIDO_REQUIRED_FIELD(action_min),
      FIDO_REQUIRED_FIELD(action_max),
      FIDO_FIELD(seed),
      FIDO_FIELD(hidden_layers),
      FIDO_FIELD(hidden_activation),
      FIDO_FIELD(wires),
      FIDO_FIELD(trainer),
      FIDO_FIELD(smoothing),
      FIDO_FIELD(interpolation_k),
      FIDO_FIELD(learning_rate),
      FIDO_FIELD(discount),
      FIDO_FIELD(wire_steps),
      FIDO_FIELD(wire_step_size),
      FIDO_FIELD(wire_action_step_size),
      FIDO_FIELD(network_steps),
      FIDO_FIELD(adaptive_temperature),
      FIDO_FIELD(temperature_scale),
      FIDO_FIELD(temperature_floor),
      FIDO_FIELD(temperature_ceiling),
      FIDO_FIELD(fixed_temperature),
      FIDO_FIELD(random_candidates),
      FIDO_FIELD(local_candidates),
      FIDO_FIELD(local_spread),
      FIDO_FIELD(experience_replay),
      FIDO_FIELD(replay_capacity),
      FIDO_FIELD(replay_half_life),
      FIDO_FIELD(replay_scale),
      FIDO_FIELD(replay_min),
      FIDO_FIELD(replay_max),
      FIDO_FIELD(architecture_search),
      FIDO_FIELD(architecture_interval),
      FIDO_FIELD(min_hidden),
      FIDO_FIELD(max_hidden),
      FIDO_FIELD(min_wires),
      FIDO_FIELD(max_wires),
      FIDO_FIELD(spsa_gain),
      FIDO_FIELD(spsa_perturbation),
      FIDO_FIELD(spsa_sample),
      FIDO_FIELD(spsa_epochs),
      FIDO_FIELD(spread_initial_wires),
  };
}

ConfigFields<DiscreteQLearnerConfig> discrete_q_learner_fields() {
  using C = DiscreteQLearnerConfig;
  return {
      FIDO_REQUIRED_FIELD(state_dims),
      FIDO_REQUIRED_FIELD(actions),
      FIDO_FIELD(seed),
      FIDO_FIELD(hidden_layers),
      FIDO_FIELD(hidden_activation),
      FIDO_FIELD(trainer),
      FIDO_FIELD(learning_rate),
      FIDO_FIELD(discount),
      FIDO_FIELD(network_steps),
      FIDO_FIELD(exploration),
      FIDO_FIELD(temperature),
      FIDO_FIELD(epsilon),
      FIDO_FIELD(experience_replay),
      FIDO_FIELD(replay_capacity),
      FIDO_FIELD(replays_per_reward),
  };
}

ConfigFields<KernelQLearnerConfig> kernel_q_learner_fields() {
  using C = KernelQLearnerConfig;
  return {
      FIDO_REQUIRED_FIELD(state_dims),
      FIDO_REQUIRED_FIELD(action_min),
      FIDO_REQUIRED_FIELD(action_max),
      FIDO_FIELD(seed),
      FIDO_FIELD(memory_capacity),
      FIDO_FIELD(discount),
      FIDO_FIELD(targets_per_reward),
      FIDO_FIELD(state_length_scales),
      FIDO_FIELD(action_length_scales),
      FIDO_FIELD(linear_weights),
      FIDO_FIELD(noise_variances),
      FIDO_FIELD(state_degrees),
      FIDO_FIELD(shared_action_weights),
      FIDO_FIELD(state_length_prior),
      FIDO_FIELD(state_length_prior_width),
      FIDO_FIELD(local_variance),
      FIDO_FIELD(local_variance_scales),
      FIDO_FIELD(local_variance_prior_width),
      FIDO_FIELD(pure_action_weight),
      FIDO_FIELD(action_length_hold_points),
      FIDO_FIELD(search_points),
      FIDO_FIELD(exploration),
      FIDO_FIELD(change_window),
      FIDO_FIELD(change_threshold),
  };
}

constexpr const char* kControlSystemDoc =
    R"(Fido's control system: wire-fitted Q-learning with a neural network (the paper's learner).

    fido = ControlSystem(state_dims=1, action_min=[0.0], action_max=[1.0], seed=7)
    action = fido.choose_action([light])     # a NumPy array inside the action box
    ...                                      # act
    fido.reward(0.8, [light_after])          # graded reward, -1 (bad) to +1 (good)

Every keyword below is a field of the C++ ControlSystemConfig (include/fido/control_system.h
documents units and ranges); only state_dims, action_min and action_max are needed. Enums are
strings (hidden_activation: 'sigmoid', 'tanh', 'relu', 'linear'); trainer is a dict of
TrainerConfig fields ('kind': 'sgd', 'adadelta' or 'adam', 'learning_rate', 'momentum', 'rho',
'epsilon', 'beta1', 'beta2'), those left out taking TrainerConfig's defaults.

Calls on one learner from several threads are serialised; reward() and learn() release the GIL.
copy.copy, copy.deepcopy and pickle clone the whole learner.)";

constexpr const char* kDiscreteQLearnerDoc =
    R"(The baseline: discrete Q-learning with one network output per discrete action.

    grid = action_grid([0.0], [1.0], 5)             # 5 actions: 0, 0.25, ..., 1
    baseline = DiscreteQLearner(state_dims=1, actions=grid, seed=7)

`actions` is a list of actions of equal size (or a 2-D NumPy array). Every keyword below is a field
of the C++ DiscreteQLearnerConfig (include/fido/discrete_q_learner.h); exploration is 'boltzmann'
or 'epsilon_greedy'; trainer is a dict as for ControlSystem.)";

constexpr const char* kKernelQLearnerDoc =
    R"(The learner for few rewards: kernel (Gaussian-process) Q-learning over (state, action).

    learner = KernelQLearner(state_dims=1, action_min=[0.0], action_max=[1.0], seed=7)
    action = learner.choose_action([light])  # optimistic: the mean plus `exploration` sigmas
    learner.reward(0.8, [light_after])

It needs far fewer rewards than ControlSystem on the benchmark, at the price of memory that grows
with the points it keeps (memory_capacity), so it is for robots with a Linux board. Every keyword
below is a field of the C++ KernelQLearnerConfig (include/fido/kernel_q_learner.h documents each);
only state_dims, action_min and action_max (at most 12 dimensions) are needed. The grids
(state_length_scales, ..., state_degrees) are lists the hyperparameter search picks from.

stats().temperature is the exploration weight and stats().architecture_changes counts the
hyperparameter moves; there are no neurons or wires. Calls on one learner from several threads are
serialised; reward() and learn() release the GIL. copy.copy, copy.deepcopy and pickle clone the
whole learner.)";

void bind_control_system(py::module_& m) {
  auto cls =
      bind_learner<ControlSystem>(m, "ControlSystem", kControlSystemDoc, control_system_fields());
  bind_learn(cls);
  bind_uncertainty(cls, "Paper §3.2: mean squared change of the wires at the last reward.");
  cls.def_property_readonly(
      "temperature",
      [](Held<ControlSystem>& self) {
        const LearnerLock lock(self);
        return self.value.temperature();
      },
      "The Eq. 7 exploration temperature now in use.");
  cls.def(
      "adapt_architecture",
      [](Held<ControlSystem>& self) {
        bool changed = false;
        run_without_gil(self, [&] { changed = self.value.adapt_architecture(); });
        return changed;
      },
      "One architecture step now (SPSA over neurons and wires, Eq. 8-10), whatever "
      "architecture_search says; True when the model's shape changed. Runs without the GIL.");
}

void bind_discrete_q_learner(py::module_& m) {
  bind_learner<DiscreteQLearner>(m, "DiscreteQLearner", kDiscreteQLearnerDoc,
                                 discrete_q_learner_fields());
  m.def(
      "action_grid",
      [](py::handle action_min, py::handle action_max, py::handle levels) {
        const Doubles lo(action_min, "action_min"), hi(action_max, "action_max");
        return to_numpy(action_grid(lo.span(), hi.span(), to_unsigned(levels, "levels")));
      },
      py::arg("action_min"), py::arg("action_max"), py::arg("levels"),
      "A grid of `levels` evenly spaced values per dimension over the box: a NumPy array of "
      "levels**dims rows, one action each, for DiscreteQLearner(actions=...).");
  set_public_module(m.attr("action_grid"), "fido");
}

void bind_kernel_q_learner(py::module_& m) {
  auto cls = bind_learner<KernelQLearner>(m, "KernelQLearner", kKernelQLearnerDoc,
                                          kernel_q_learner_fields());
  bind_learn(cls);
  cls.def(
      "learn_credited",
      [](Held<KernelQLearner>& self, py::iterable group, py::handle reward, double reward_noise) {
        // Each member: (state, action, new_state, weight).
        std::deque<Doubles> parts;  // Doubles neither copies nor moves
        std::vector<double> weights;
        for (py::handle member : group) {
          if (!py::isinstance<py::sequence>(member) || py::len(member) != 4) {
            throw py::value_error("learn_credited: each member is (state, action, new_state, weight)");
          }
          const auto t = py::reinterpret_borrow<py::sequence>(member);
          parts.emplace_back(t[0], "state");
          parts.emplace_back(t[1], "action");
          parts.emplace_back(t[2], "new_state");
          weights.push_back(to_double(t[3], "weight"));
        }
        std::vector<CreditedTransition> members;
        for (std::size_t j = 0; j < weights.size(); ++j) {
          members.push_back({parts[3 * j].span(), parts[3 * j + 1].span(), parts[3 * j + 2].span(), weights[j]});
        }
        const double r = to_double(reward, "reward");
        run_without_gil(self, [&] { self.value.learn_credited(members, r, reward_noise); });
      },
      py::arg("group"), py::arg("reward"), py::arg("reward_noise") = 0.2,
      "Learns a reward that rates one transition of `group` (a list of (state, action, new_state, "
      "weight) tuples, weight > 0 its prior probability) without saying which: DelayedCredit's rule "
      "'mixture' (C++ KernelQLearner::learn_credited). Raises ValueError, changing nothing, for a "
      "bad member, an empty group or more than 64 members. Runs without the GIL.");
  bind_uncertainty(cls,
                   "The posterior standard deviation of Q at the last action chosen, as a share of "
                   "its prior standard deviation there: 1 knows nothing, 0 is certain. 1 before "
                   "the first choice.");
  m.def(
      "live_training_config",
      [](py::object rule) {
        // What live_training_config() changes in a config: the one grid it searches, and for the
        // credit rule mixture the memory.
        const KernelQLearnerConfig base{};
        KernelQLearnerConfig live = live_training_config(base);
        if (!rule.is_none()) live = live_training_config(live, parse_credit_rule(rule.cast<std::string>()));
        py::list scales;
        for (double v : live.local_variance_scales) scales.append(v);
        py::dict kwargs;
        kwargs["local_variance_scales"] = scales;
        if (live.memory_capacity != base.memory_capacity) kwargs["memory_capacity"] = live.memory_capacity;
        return kwargs;
      },
      py::arg("rule") = py::none(),
      "The KernelQLearner keywords of C++ fido::live_training_config(), for live training with "
      "DelayedCredit (fido serve --pace live gives them to a new kernel learner): "
      "KernelQLearner(state_dims=..., action_min=..., action_max=..., **fido.live_training_config()). "
      "The default KernelQLearner already searches the same grid. rule: the credit rule the learner "
      "will train under; 'mixture' adds memory_capacity=384 (C++ kLiveMixtureMemory).");
  set_public_module(m.attr("live_training_config"), "fido");
}

// The Python object of a learner that fido::load_learner or fido::learner_from_bytes opened: an
// object of its own class (ControlSystem, DiscreteQLearner or KernelQLearner). Needs the GIL.
template <class L>
bool hold_as(std::unique_ptr<Learner>& learner, py::object& out) {
  auto* concrete = dynamic_cast<L*>(learner.get());
  if (concrete == nullptr) return false;
  out = py::cast(std::make_unique<Held<L>>(std::move(*concrete)));
  return true;
}

py::object hold(std::unique_ptr<Learner> learner) {
  py::object out;
  if (hold_as<ControlSystem>(learner, out) || hold_as<DiscreteQLearner>(learner, out) ||
      hold_as<KernelQLearner>(learner, out)) {
    return out;
  }
  throw ModelError("<memory>: holds a kind of learner the Python package does not know");
}

void bind_model_files(py::module_& m) {
  m.def(
      "load_learner",
      [](const std::filesystem::path& path) {
        std::unique_ptr<Learner> learner;
        {
          const py::gil_scoped_release release;
          learner = load_learner(path);
        }
        return hold(std::move(learner));
      },
      py::arg("path"),
      "Loads the model in `path` (str or os.PathLike) of whichever learner wrote it, from Python "
      "or C++: a ControlSystem, DiscreteQLearner or KernelQLearner that continues exactly where "
      "the saved one stopped. Raises ModelError for a missing, truncated, corrupted or foreign "
      "file.");
  set_public_module(m.attr("load_learner"), "fido");
  m.def(
      "learner_from_bytes",
      [](const py::buffer& data) {
        const py::buffer_info info = data.request();
        if (info.ndim != 1 || info.itemsize != 1 || (info.ndim == 1 && info.strides[0] != 1)) {
          throw py::type_error("learner_from_bytes: data must be contiguous bytes");
        }
        const std::span<const std::uint8_t> bytes(static_cast<const std::uint8_t*>(info.ptr),
                                                  static_cast<std::size_t>(info.size));
        return hold(learner_from_bytes(bytes));
      },
      py::arg("data"),
      "The learner in to_bytes()'s output (bytes, bytearray or memoryview) of any learner, as an "
      "object of its own class. Raises ModelError for bad data.");
  set_public_module(m.attr("learner_from_bytes"), "fido");
}

}  // namespace

void bind_learners(py::module_& m) {
  bind_learner_interface(m);
  bind_control_system(m);
  bind_discrete_q_learner(m);
  bind_kernel_q_learner(m);
  bind_model_files(m);
}

}  // namespace fido::python
