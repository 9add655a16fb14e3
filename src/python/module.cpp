// The Python extension module fido._fido, which the package fido (src/python/fido) re-exports.
#include <fido/errors.h>
#include <fido/version.h>
#include <pybind11/pybind11.h>

#include <string>

#include "python/bind_learner.h"
#include "python/bindings.h"

PYBIND11_MODULE(_fido, m) {
  namespace py = pybind11;
  using fido::python::set_public_module;
  m.doc() = "Fido's C++ core (import fido instead).";
  m.attr("__version__") = std::to_string(fido::kVersionMajor) + "." +
                          std::to_string(fido::kVersionMinor) + "." +
                          std::to_string(fido::kVersionPatch);
  auto& model_error = py::register_exception<fido::ModelError>(m, "ModelError", PyExc_Exception);
  model_error.attr("__doc__") =
      "A model file or buffer could not be read (missing, truncated, corrupted, of another kind, "
      "or "
      "written by a newer format version), or save() failed. The message starts with the file "
      "name, or '<memory>' for bytes.";
  set_public_module(model_error, "fido");
  fido::python::bind_learners(m);
  fido::python::bind_delayed_credit(m);
  auto sim = m.def_submodule("_sim");
  fido::python::bind_sim(sim);
}
