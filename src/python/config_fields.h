// Config structs as Python keywords: a learner's constructor takes every field of its config struct
// as a keyword with the field's name, and its `config` property gives them back as a dict.
//
// Each config has one table (ConfigFields) that names its fields and points at the members; the
// defaults are never written down here: they are read off a default-constructed struct, so they
// are the C++ defaults by construction. Adding a learner means writing its table.
#pragma once

#include <pybind11/pybind11.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "python/convert.h"

namespace fido::python {

template <class Config>
struct ConfigField {
  std::string name;
  bool required = false;                         // a missing required keyword raises TypeError
  std::function<void(Config&, py::handle)> set;  // raises TypeError / ValueError naming the field
  std::function<py::object(const Config&)> get;
};

template <class Config>
using ConfigFields = std::vector<ConfigField<Config>>;

// The field `name` of Config, stored in `member`.
template <class Config, class T>
ConfigField<Config> field(const char* name, T Config::*member, bool required = false) {
  return {name, required,
          [member, name](Config& config, py::handle value) { assign(config.*member, value, name); },
          [member](const Config& config) { return to_python(config.*member); }};
}

// The table entry of Config member `member` (with `using C = Config;` in scope), whose keyword is
// the member's own name.
#define FIDO_FIELD(member) ::fido::python::field(#member, &C::member)
#define FIDO_REQUIRED_FIELD(member) ::fido::python::field(#member, &C::member, /*required=*/true)

// TypeError for a keyword that is no field, with the closest field names as a hint.
[[noreturn]] void unknown_keyword(const std::string& owner, const std::string& keyword,
                                  const std::vector<std::string>& names);

// A Config from keywords: the defaults, with every keyword given applied in turn. Raises
// TypeError for an unknown or missing required keyword and for a value of the wrong type, and
// ValueError for an unusable value such as a negative count. The config's own rules (ranges,
// consistency) are checked by the learner's constructor, which raises ValueError.
template <class Config>
Config config_from(const ConfigFields<Config>& fields, const py::dict& keywords,
                   const std::string& owner) {
  Config config;
  for (const auto& [key, value] : keywords) {
    const std::string name = py::cast<std::string>(key);
    const auto it = std::find_if(fields.begin(), fields.end(),
                                 [&](const ConfigField<Config>& f) { return f.name == name; });
    if (it == fields.end()) {
      std::vector<std::string> names;
      for (const auto& f : fields) names.push_back(f.name);
      unknown_keyword(owner, name, names);
    }
    try {
      it->set(config, value);
    } catch (const py::type_error& e) {
      throw py::type_error(owner + ": " + e.what());
    } catch (const py::value_error& e) {
      throw py::value_error(owner + ": " + e.what());
    }
  }
  for (const auto& f : fields) {
    if (f.required && !keywords.contains(f.name)) {
      throw py::type_error(owner + "() missing required keyword argument: '" + f.name + "'");
    }
  }
  return config;
}

template <class Config>
py::dict config_dict(const ConfigFields<Config>& fields, const Config& config) {
  py::dict out;
  for (const auto& f : fields) out[py::str(f.name)] = f.get(config);
  return out;
}

// "name (required)" or "name=default" for each field, one a line, for docstrings.
template <class Config>
std::string keywords_doc(const ConfigFields<Config>& fields) {
  const Config defaults;
  std::string doc;
  for (const auto& f : fields) {
    doc += "    " + f.name;
    doc += f.required ? std::string(" (required)")
                      : "=" + py::cast<std::string>(py::repr(f.get(defaults)));
    doc += "\n";
  }
  return doc;
}

}  // namespace fido::python
