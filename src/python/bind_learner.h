// How a C++ learner becomes a Python class (fido.ControlSystem, fido.DiscreteQLearner, ...).
//
// Every Python learner object holds its C++ learner in a Held<L>, under the common base
// HeldLearner that fido.Learner binds: the interface of fido::Learner (choose_action, best_action,
// reward, reset, stats) is bound once, on that base. bind_learner<L>() adds what each concrete
// learner has in the same shape: the keyword constructor, `config`, save/load, to_bytes/from_bytes,
// pickling and copying. Binding a new learner is its config table and one bind_learner() call,
// plus bind_learn() / bind_uncertainty() where it has those.
//
// Threads: reward() and learn() run without the GIL, so that a robot program's other Python threads
// keep running. A C++ learner is not thread-safe, so each held learner has a mutex that every call
// takes; a call that finds it taken waits without the GIL. Arguments are converted (and copied)
// before the mutex is taken, so no Python code runs while a call holds it.
#pragma once

#include <fido/learner.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "python/config_fields.h"
#include "python/convert.h"

namespace fido::python {

struct HeldLearner {
  virtual ~HeldLearner() = default;
  virtual Learner& learner() = 0;
  std::mutex mutex;
};

template <class L>
struct Held final : HeldLearner {
  explicit Held(L l) : value(std::move(l)) {}
  Learner& learner() override { return value; }
  L value;
};

// Holds a learner's mutex for a scope; waits for it without the GIL.
class LearnerLock {
 public:
  explicit LearnerLock(HeldLearner& held) : lock_(held.mutex, std::try_to_lock) {
    if (!lock_.owns_lock()) {
      const py::gil_scoped_release release;
      lock_.lock();
    }
  }

 private:
  std::unique_lock<std::mutex> lock_;
};

// Runs `work` on the learner without the GIL, holding its mutex.
template <class Work>
void run_without_gil(HeldLearner& held, Work&& work) {
  const py::gil_scoped_release release;
  const std::lock_guard lock(held.mutex);
  work();
}

// Sets the public module name ("fido") on a class or function bound in the private extension
// module, so that repr(), help() and pickle name what users import.
void set_public_module(py::handle object, const char* module);

// Binds fido.Learner (the interface every learner shares) and fido.LearnerStats.
void bind_learner_interface(py::module_& m);

// Binds class `name` for learner L with config Config, whose fields are `fields`. `doc` describes
// the class; the keywords and their defaults are appended to it.
template <class L, class Config>
py::class_<Held<L>, HeldLearner> bind_learner(py::module_& m, const char* name,
                                              const std::string& doc, ConfigFields<Config> fields) {
  using Class = py::class_<Held<L>, HeldLearner>;
  const auto table = std::make_shared<const ConfigFields<Config>>(std::move(fields));
  const std::string keywords = std::string("\n\nKeywords (the fields of fido::") + name +
                               "Config, with the same names and defaults):\n" +
                               keywords_doc(*table);
  Class cls(m, name, (doc + keywords).c_str());
  set_public_module(cls, "fido");
  const std::string owner = name;

  cls.def(py::init([table, owner](const py::kwargs& keywords_given) {
            return std::make_unique<Held<L>>(L(config_from(*table, keywords_given, owner)));
          }),
          ("Builds a learner from keywords; see the class docstring for all of them. Raises "
           "TypeError for an unknown keyword or a value of the wrong type, ValueError for an "
           "invalid value (with the C++ message)." +
           keywords)
              .c_str());

  cls.def_property_readonly(
      "config",
      [table](Held<L>& self) {
        Config config;
        {
          const LearnerLock lock(self);
          config = self.value.config();
        }
        return config_dict(*table, config);
      },
      "The config as a dict of keywords: type(learner)(**learner.config) builds a fresh learner "
      "with the same config.");

  cls.def(
      "save",
      [](Held<L>& self, const std::filesystem::path& path) {
        run_without_gil(self, [&] { self.value.save(path); });
      },
      py::arg("path"),
      "Saves the whole learner to `path` (str or os.PathLike), atomically. Raises ModelError on "
      "an I/O failure.");
  cls.def_static(
      "load",
      [](const std::filesystem::path& path) {
        const py::gil_scoped_release release;
        return std::make_unique<Held<L>>(L::load(path));
      },
      py::arg("path"),
      "Loads a learner saved by save() (from Python or C++); it continues exactly where the saved "
      "one stopped. Raises ModelError for a missing, truncated, corrupted or foreign file.");
  cls.def(
      "to_bytes",
      [](Held<L>& self) {
        std::vector<std::uint8_t> bytes;
        {
          const LearnerLock lock(self);
          bytes = self.value.to_bytes();
        }
        return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
      },
      "The whole learner as bytes, in the format of save().");
  cls.def_static(
      "from_bytes",
      [](const py::buffer& data) {
        const py::buffer_info info = data.request();
        if (info.ndim != 1 || info.itemsize != 1 || (info.ndim == 1 && info.strides[0] != 1)) {
          throw py::type_error("from_bytes: data must be contiguous bytes");
        }
        const std::span<const std::uint8_t> bytes(static_cast<const std::uint8_t*>(info.ptr),
                                                  static_cast<std::size_t>(info.size));
        return std::make_unique<Held<L>>(L::from_bytes(bytes));
      },
      py::arg("data"),
      "A learner from to_bytes()'s output (bytes, bytearray or memoryview). Raises ModelError for "
      "bad data.");

  const auto copy = [](Held<L>& self) {
    const LearnerLock lock(self);
    return std::make_unique<Held<L>>(self.value);
  };
  cls.def("__copy__", copy, "A clone: the whole learner, independent of this one.");
  cls.def(
      "__deepcopy__", [copy](Held<L>& self, const py::dict&) { return copy(self); },
      py::arg("memo"), "A clone, as __copy__ (a learner holds no Python objects).");
  cls.def(py::pickle(
      [](Held<L>& self) {
        std::vector<std::uint8_t> bytes;
        {
          const LearnerLock lock(self);
          bytes = self.value.to_bytes();
        }
        return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
      },
      [](const py::bytes& state) {
        const std::string_view view = state;
        const std::span<const std::uint8_t> bytes(
            reinterpret_cast<const std::uint8_t*>(view.data()), view.size());
        return std::make_unique<Held<L>>(L::from_bytes(bytes));
      }));
  return cls;
}

// learn(state, action, reward, new_state), for learners that learn from observed experiences.
template <class L>
void bind_learn(py::class_<Held<L>, HeldLearner>& cls) {
  cls.def(
      "learn",
      [](Held<L>& self, py::handle state, py::handle action, py::handle reward,
         py::handle new_state) {
        const Doubles s(state, "state"), a(action, "action"), next(new_state, "new_state");
        const double r = to_double(reward, "reward");
        run_without_gil(self, [&] { self.value.learn(s.span(), a.span(), r, next.span()); });
      },
      py::arg("state"), py::arg("action"), py::arg("reward"), py::arg("new_state"),
      "Learns from an experience the caller observed: `action` (clamped into the box) taken in "
      "`state` earned `reward` and led to `new_state`. Counts as a reward in stats(); the pending "
      "action, if any, stays. Runs without the GIL.");
}

// The `uncertainty` property (paper §3.2) for learners that track it.
template <class L>
void bind_uncertainty(py::class_<Held<L>, HeldLearner>& cls, const char* doc) {
  cls.def_property_readonly(
      "uncertainty",
      [](Held<L>& self) {
        const LearnerLock lock(self);
        return self.value.uncertainty();
      },
      doc);
}

}  // namespace fido::python
