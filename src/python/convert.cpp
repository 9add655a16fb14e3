#include "python/convert.h"

#include <pybind11/stl.h>

#include <algorithm>
#include <cstring>
#include <utility>

#include "python/config_fields.h"

namespace fido::python {
namespace {

std::string type_name(py::handle value) { return Py_TYPE(value.ptr())->tp_name; }

bool is_text(py::handle value) {
  return PyUnicode_Check(value.ptr()) || PyBytes_Check(value.ptr()) ||
         PyByteArray_Check(value.ptr());
}

[[noreturn]] void not_numbers(py::handle value, const char* what) {
  throw py::type_error(std::string(what) +
                       " must be a sequence of numbers (a list, a tuple or a "
                       "NumPy array), not " +
                       type_name(value));
}

// The number in a list or tuple item; false when it is not a real number.
bool item_to_double(PyObject* item, double& out) {
  if (PyFloat_CheckExact(item)) {
    out = PyFloat_AS_DOUBLE(item);
    return true;
  }
  if (PyUnicode_Check(item) || PyBytes_Check(item) || !PyNumber_Check(item)) return false;
  out = PyFloat_AsDouble(item);
  if (out == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    return false;
  }
  return true;
}

// A name <-> enumerator table for an enum exposed as strings.
template <class E>
struct EnumName {
  const char* name;
  E value;
};

template <class E, std::size_t N>
E enum_from(const EnumName<E> (&names)[N], py::handle value, const std::string& field) {
  std::string valid;
  for (const auto& n : names) valid += std::string(valid.empty() ? "" : ", ") + "'" + n.name + "'";
  if (!PyUnicode_Check(value.ptr())) {
    throw py::type_error(field + " must be a str, one of " + valid + "; not " + type_name(value));
  }
  const auto text = py::cast<std::string>(value);
  for (const auto& n : names) {
    if (text == n.name) return n.value;
  }
  throw py::value_error(field + " = '" + text + "': must be one of " + valid);
}

template <class E, std::size_t N>
py::object enum_to(const EnumName<E> (&names)[N], E value) {
  for (const auto& n : names) {
    if (n.value == value) return py::str(n.name);
  }
  return py::int_(static_cast<int>(value));  // unreachable for a validated config
}

constexpr EnumName<nn::Activation> kActivations[] = {{"sigmoid", nn::Activation::sigmoid},
                                                     {"tanh", nn::Activation::tanh},
                                                     {"relu", nn::Activation::relu},
                                                     {"linear", nn::Activation::linear}};
constexpr EnumName<nn::TrainerKind> kTrainerKinds[] = {{"sgd", nn::TrainerKind::sgd},
                                                       {"adadelta", nn::TrainerKind::adadelta},
                                                       {"adam", nn::TrainerKind::adam}};
constexpr EnumName<Exploration> kExplorations[] = {{"boltzmann", Exploration::boltzmann},
                                                   {"epsilon_greedy", Exploration::epsilon_greedy}};

const ConfigFields<nn::TrainerConfig>& trainer_fields() {
  using C = nn::TrainerConfig;
  static const ConfigFields<C> fields = {
      FIDO_FIELD(kind),    FIDO_FIELD(learning_rate), FIDO_FIELD(momentum), FIDO_FIELD(rho),
      FIDO_FIELD(epsilon), FIDO_FIELD(beta1),         FIDO_FIELD(beta2),
  };
  return fields;
}

}  // namespace

Doubles::Doubles(py::handle value, const char* what) {
  PyObject* obj = value.ptr();
  if (PyList_Check(obj) || PyTuple_Check(obj)) {
    const auto n = static_cast<std::size_t>(PySequence_Fast_GET_SIZE(obj));
    PyObject** items = PySequence_Fast_ITEMS(obj);
    double* out = allocate(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!item_to_double(items[i], out[i])) {
        throw py::type_error(std::string(what) + "[" + std::to_string(i) +
                             "] must be a number, not " + type_name(items[i]));
      }
    }
    return;
  }
  if (is_text(value) || value.is_none()) not_numbers(value, what);
  // NumPy arrays, and whatever else NumPy can make a float array of.
  auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!array) not_numbers(value, what);
  if (array.ndim() != 1) {
    throw py::value_error(std::string(what) + " must be one-dimensional, not " +
                          std::to_string(array.ndim()) + "-dimensional");
  }
  const auto n = static_cast<std::size_t>(array.size());
  if (n > 0) std::memcpy(allocate(n), array.data(), n * sizeof(double));
}

double* Doubles::allocate(std::size_t n) {
  size_ = n;
  if (n <= kInline) {
    data_ = inline_.data();
    return inline_.data();
  }
  heap_.resize(n);
  data_ = heap_.data();
  return heap_.data();
}

py::array_t<double> to_numpy(std::span<const double> values) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::array_t<double> to_numpy(const std::vector<std::vector<double>>& rows) {
  const std::size_t cols = rows.empty() ? 0 : rows.front().size();
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(cols)});
  double* data = out.mutable_data();
  for (const auto& row : rows) data = std::copy(row.begin(), row.end(), data);
  return out;
}

double to_double(py::handle value, const std::string& what) {
  double out = 0.0;
  if (!item_to_double(value.ptr(), out)) {
    throw py::type_error(what + " must be a real number, not " + type_name(value));
  }
  return out;
}

std::uint64_t to_unsigned(py::handle value, const std::string& what) {
  PyObject* obj = value.ptr();
  if (PyBool_Check(obj) || !PyIndex_Check(obj)) {
    throw py::type_error(what + " must be an int, not " + type_name(value));
  }
  const py::int_ number = py::reinterpret_steal<py::int_>(PyNumber_Index(obj));
  if (!number) throw py::error_already_set();
  int overflow = 0;
  const long long signed_value = PyLong_AsLongLongAndOverflow(number.ptr(), &overflow);
  if (overflow < 0 || (overflow == 0 && signed_value < 0)) {
    throw py::value_error(what + " = " + py::cast<std::string>(py::repr(number)) +
                          ": must be >= 0");
  }
  const unsigned long long v = PyLong_AsUnsignedLongLong(number.ptr());
  if (PyErr_Occurred()) {
    PyErr_Clear();
    throw py::value_error(what + " = " + py::cast<std::string>(py::repr(number)) +
                          ": must be < 2**64");
  }
  return v;
}

bool to_bool(py::handle value, const std::string& what) {
  if (!PyBool_Check(value.ptr()))
    throw py::type_error(what + " must be a bool, not " + type_name(value));
  return value.ptr() == Py_True;
}

void assign(double& out, py::handle value, const std::string& name) {
  out = to_double(value, name);
}
void assign(bool& out, py::handle value, const std::string& name) { out = to_bool(value, name); }

void assign(std::vector<double>& out, py::handle value, const std::string& name) {
  const Doubles values(value, name.c_str());
  out.assign(values.span().begin(), values.span().end());
}

// A list of values of one kind; `expected` says what, for the TypeError.
template <class T>
void assign_sequence(std::vector<T>& out, py::handle value, const std::string& name,
                     const char* expected) {
  if (is_text(value) || !PySequence_Check(value.ptr())) {
    throw py::type_error(name + " must be " + expected + ", not " + type_name(value));
  }
  const auto items = py::reinterpret_borrow<py::sequence>(value);
  std::vector<T> result(items.size());
  for (std::size_t i = 0; i < result.size(); ++i) {
    // An owned reference: the items of a NumPy array, say, are new objects that live only as
    // long as someone holds them.
    const py::object item = items[i];
    assign(result[i], item, name + "[" + std::to_string(i) + "]");
  }
  out = std::move(result);
}

void assign(std::vector<std::size_t>& out, py::handle value, const std::string& name) {
  assign_sequence(out, value, name, "a sequence of ints");
}

void assign(std::vector<std::vector<double>>& out, py::handle value, const std::string& name) {
  assign_sequence(out, value, name, "a sequence of sequences of numbers (or a 2-D NumPy array)");
}

void assign(nn::Activation& out, py::handle value, const std::string& name) {
  out = enum_from(kActivations, value, name);
}
void assign(nn::TrainerKind& out, py::handle value, const std::string& name) {
  out = enum_from(kTrainerKinds, value, name);
}
void assign(Exploration& out, py::handle value, const std::string& name) {
  out = enum_from(kExplorations, value, name);
}

// A dict of TrainerConfig fields; those left out keep nn::TrainerConfig's own defaults (as a C++
// aggregate such as {TrainerKind::adam, 0.01} does).
void assign(nn::TrainerConfig& out, py::handle value, const std::string& name) {
  if (!PyDict_Check(value.ptr())) {
    throw py::type_error(name + " must be a dict of trainer fields, not " + type_name(value));
  }
  out = config_from(trainer_fields(), py::reinterpret_borrow<py::dict>(value), name);
}

py::object to_python(double value) { return py::float_(value); }
py::object to_python(bool value) { return py::bool_(value); }
py::object to_python(const std::vector<double>& value) {
  py::list out;
  for (const double v : value) out.append(to_python(v));
  return out;
}
py::object to_python(const std::vector<std::size_t>& value) {
  py::list out;
  for (const std::size_t v : value) out.append(to_python(v));
  return out;
}
py::object to_python(const std::vector<std::vector<double>>& value) {
  py::list out;
  for (const auto& row : value) out.append(to_python(row));
  return out;
}
py::object to_python(nn::Activation value) { return enum_to(kActivations, value); }
py::object to_python(nn::TrainerKind value) { return enum_to(kTrainerKinds, value); }
py::object to_python(Exploration value) { return enum_to(kExplorations, value); }
py::object to_python(const nn::TrainerConfig& value) {
  return config_dict(trainer_fields(), value);
}

void unknown_keyword(const std::string& owner, const std::string& keyword,
                     const std::vector<std::string>& names) {
  std::string message = owner + "() got an unexpected keyword argument '" + keyword + "'";
  const py::list close =
      py::module_::import("difflib").attr("get_close_matches")(keyword, py::cast(names), 1);
  if (!close.empty()) message += "; did you mean '" + py::cast<std::string>(close[0]) + "'?";
  throw py::type_error(message);
}

}  // namespace fido::python
