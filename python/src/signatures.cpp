// Text signatures for the bound functions: pybind11 writes each function's typed signature as
// the first line of its docstring, which help() shows but inspect.signature cannot read. CPython
// reads a signature from a docstring that starts "name(params)\n--\n\n" (__text_signature__):
// this prepends one, built from pybind11's record of the parameters (names, defaults, keyword-only
// and *args/**kwargs), to every function and method (a class's is its __init__'s).
// It reads pybind11's detail::function_record (pybind11 2.10, Debian 12): an internal that a
// new pybind11 may change; python/tests/test_stub.py fails then, naming the functions.
#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <string>

#include "typed.hpp"

namespace armkin::python {

namespace {

namespace detail = pybind11::detail;

detail::function_record* record_of(py::handle function) {
  if (!function || !PyCFunction_Check(function.ptr())) return nullptr;
  py::handle self = PyCFunction_GET_SELF(function.ptr());
  if (!self || !py::isinstance<py::capsule>(self)) return nullptr;
  auto capsule = py::reinterpret_borrow<py::capsule>(self);
  if (!detail::is_function_record_capsule(capsule)) return nullptr;
  return capsule.get_pointer<detail::function_record>();
}

/// A default value as inspect can read it back (a literal, or math.inf), or "" when it cannot.
std::string default_text(const detail::argument_record& arg) {
  if (arg.value && py::isinstance<py::float_>(arg.value)) {
    const double v = arg.value.cast<double>();
    if (std::isinf(v)) return v > 0 ? "math.inf" : "-math.inf";
  }
  if (arg.descr == nullptr) return "";
  try {
    py::module_::import("ast").attr("literal_eval")(arg.descr);
    return arg.descr;
  } catch (const py::error_already_set&) {
    return "";
  }
}

/// "(self, q, frame=None, *, all=False)" for one pybind11 function (no overloads), or "" when a
/// default cannot be written.
std::string text_signature(const detail::function_record& rec) {
  if (rec.next != nullptr) return rec.is_method ? "(self, *args, **kwargs)" : "(*args, **kwargs)";
  std::string text = "(";
  const int n = rec.nargs;
  const int kwargs_at = rec.has_kwargs ? n - 1 : -1;
  const int args_at = rec.has_args ? rec.nargs_pos : -1;
  bool star_written = rec.has_args;
  for (int i = 0; i < n; ++i) {
    if (i > 0) text += ", ";
    if (i == kwargs_at) {
      text += "**kwargs";
      continue;
    }
    if (i == args_at) {
      text += "*args";
      continue;
    }
    if (i >= rec.nargs_pos && !star_written) {
      text += "*, ";
      star_written = true;
    }
    const auto index = static_cast<size_t>(i);
    const detail::argument_record* arg = index < rec.args.size() ? &rec.args[index] : nullptr;
    if (i == 0 && rec.is_method) {
      text += "self";  // not "$self": inspect would take the record's capsule for a bound self
    } else if (arg != nullptr && arg->name != nullptr) {
      text += arg->name;
      if (arg->value) {
        const std::string value = default_text(*arg);
        if (value.empty()) return "";
        text += "=" + value;
      }
    } else {
      text += fmt::format("arg{}", rec.is_method ? i - 1 : i);
    }
    if (rec.nargs_pos_only > 0 && i + 1 == rec.nargs_pos_only) text += ", /";
  }
  return text + ")";
}

/// Prepends "name(params)\n--\n\n" to the docstring of a pybind11 function (nothing for an
/// object that is not one). inspect.signature(cls) reads the one of cls.__init__.
void add_text_signature(py::handle function) {
  detail::function_record* rec = record_of(function);
  if (rec == nullptr || rec->def == nullptr) return;
  const char* doc = rec->def->ml_doc != nullptr ? rec->def->ml_doc : "";
  if (std::strstr(doc, "\n--\n\n") != nullptr) return;  // done already
  const std::string params = text_signature(*rec);
  if (params.empty()) return;
  const std::string text = fmt::format("{}{}\n--\n\n{}", rec->name, params, doc);
  std::free(const_cast<char*>(rec->def->ml_doc));  // pybind11 allocated it with strdup
  rec->def->ml_doc = strdup(text.c_str());
}

void add_class_signatures(py::handle cls) {
  const py::dict members = cls.attr("__dict__");
  for (const auto& item : members) {
    if (py::isinstance<py::type>(item.second)) continue;
    add_text_signature(detail::get_function(py::getattr(cls, item.first)));
  }
}

}  // namespace

void add_text_signatures(py::module_& m) {
  const std::string module_name = py::str(m.attr("__name__"));
  for (const auto& item : py::dict(m.attr("__dict__"))) {
    py::handle value = item.second;
    if (py::isinstance<py::type>(value)) {
      if (py::hasattr(value, "__module__") &&
          py::str(value.attr("__module__")).cast<std::string>() == module_name) {
        add_class_signatures(value);
      }
    } else {
      add_text_signature(value);
    }
  }
}

}  // namespace armkin::python
