// Conversions between Python values and the C++ API's types, for the Python extension (src/python).
//
// Error channels, as Python users expect them: a value of the wrong type (a string for a number,
// None for a state) raises TypeError; a value of the right type that the C++ API rejects (a wrong
// length, NaN, an invalid config) raises ValueError with the C++ message, because pybind11 turns
// std::invalid_argument into ValueError. Conversions happen before any learner is touched, so a
// bad argument leaves the learner unchanged.
#pragma once

#include <fido/discrete_q_learner.h>
#include <fido/nn/activation.h>
#include <fido/nn/trainer.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace fido::python {

namespace py = pybind11;

// A state or an action from Python: a list or tuple of numbers, or anything NumPy turns into a
// one-dimensional float array (a NumPy array of any real dtype). The values are copied, so they
// stay valid without the GIL and whatever the caller does to its array meanwhile; up to kInline
// values need no allocation.
class Doubles {
 public:
  // `what` names the argument in error messages ("state", "new_state", ...).
  Doubles(py::handle value, const char* what);
  Doubles(const Doubles&) = delete;
  Doubles& operator=(const Doubles&) = delete;

  std::span<const double> span() const { return {data_, size_}; }

 private:
  static constexpr std::size_t kInline = 16;
  double* allocate(std::size_t n);

  std::array<double, kInline> inline_{};
  std::vector<double> heap_;
  const double* data_ = nullptr;
  std::size_t size_ = 0;
};

// A NumPy array with a copy of `values`; two-dimensional for a list of rows of equal size.
py::array_t<double> to_numpy(std::span<const double> values);
py::array_t<double> to_numpy(const std::vector<std::vector<double>>& rows);

// Scalars; `what` names the value in the message.
double to_double(py::handle value, const std::string& what);  // TypeError unless a real number
std::uint64_t to_unsigned(py::handle value,
                          const std::string& what);       // int >= 0, else Type/ValueError
bool to_bool(py::handle value, const std::string& what);  // TypeError unless a bool

// --- Config fields: assign(field, value, name) from Python, to_python(field) back --------------
// The enums are their names as strings ("tanh", "adam", "boltzmann"); a TrainerConfig is a dict of
// its fields.
void assign(double& out, py::handle value, const std::string& name);
void assign(bool& out, py::handle value, const std::string& name);
template <class T>
requires(std::is_unsigned_v<T> && !std::is_same_v<T, bool>) void assign(T& out, py::handle value,
                                                                        const std::string& name) {
  const std::uint64_t v = to_unsigned(value, name);
  if (v > std::numeric_limits<T>::max()) throw py::value_error(name + " is too large");
  out = static_cast<T>(v);
}
void assign(std::vector<double>& out, py::handle value, const std::string& name);
void assign(std::vector<std::size_t>& out, py::handle value, const std::string& name);
void assign(std::vector<std::vector<double>>& out, py::handle value, const std::string& name);
void assign(nn::Activation& out, py::handle value, const std::string& name);
void assign(nn::TrainerKind& out, py::handle value, const std::string& name);
void assign(Exploration& out, py::handle value, const std::string& name);
void assign(nn::TrainerConfig& out, py::handle value, const std::string& name);

py::object to_python(double value);
py::object to_python(bool value);
template <class T>
requires(std::is_unsigned_v<T> && !std::is_same_v<T, bool>) py::object to_python(T value) {
  return py::int_(static_cast<std::uint64_t>(value));
}
py::object to_python(const std::vector<double>& value);
py::object to_python(const std::vector<std::size_t>& value);
py::object to_python(const std::vector<std::vector<double>>& value);
py::object to_python(nn::Activation value);
py::object to_python(nn::TrainerKind value);
py::object to_python(Exploration value);
py::object to_python(const nn::TrainerConfig& value);

}  // namespace fido::python
