// Loading models from files: URDF chains and Denavit-Hartenberg tables.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <optional>

#include "armkin/error.hpp"
#include "armkin/io/dh.hpp"
#include "armkin/io/urdf.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "typed.hpp"

namespace armkin::python {

namespace {

void bind_urdf(py::module_& m) {
  py::class_<ChainSelection>(m, "ChainSelection", "Which chain base -> tip of a URDF to load")
      .def(py::init([](std::string base, std::string tip) {
             return ChainSelection{std::move(base), std::move(tip)};
           }),
           py::arg("base") = "", py::arg("tip") = "")
      .def_readwrite("base", &ChainSelection::base, "root link; '' for the URDF root")
      .def_readwrite("tip", &ChainSelection::tip, "last link; '' for the default tip");
  m.def(
      "load_urdf_file",
      [](const std::string& path, const std::optional<ChainSelection>& chain, NotesArg notes) {
        std::vector<std::string> found;
        Model model = load_urdf_file(path, chain.value_or(ChainSelection{}), &found);
        if (!notes.is_none()) {
          for (const auto& note : found) notes.obj.attr("append")(note);
        }
        return model;
      },
      py::arg("path"), py::arg("chain") = py::none(), py::arg("notes") = py::none(),
      "Model of the chain base -> tip of a URDF file (chain None: the root to the default tip); "
      "`notes` (a list) receives the loader's notes");
  m.def(
      "load_urdf_string",
      [](const std::string& xml, const std::optional<ChainSelection>& chain,
         const std::string& source_name, NotesArg notes) {
        std::vector<std::string> found;
        Model model = load_urdf_string(xml, chain.value_or(ChainSelection{}), source_name, &found);
        if (!notes.is_none()) {
          for (const auto& note : found) notes.obj.attr("append")(note);
        }
        return model;
      },
      py::arg("xml"), py::arg("chain") = py::none(), py::arg("source_name") = "<string>",
      py::arg("notes") = py::none(), "As load_urdf_file, from URDF text");
  m.def("urdf_leaf_links", &urdf_leaf_links, py::arg("path"),
        "names of the leaf links of a URDF file: the candidate tips");
}

void bind_dh(py::module_& m) {
  py::enum_<DhConvention>(m, "DhConvention", "Which DH convention a table follows")
      .value("standard", DhConvention::standard)
      .value("modified", DhConvention::modified);

  py::class_<DhRow>(m, "DhRow", "One row of a DH table (m, rad); q adds to theta or d")
      .def(py::init([](const py::kwargs& kwargs) { return with_fields(DhRow{}, kwargs, "DhRow"); }),
           "Defaults (a revolute row of zeros), with keywords overriding fields")
      .def_readwrite("joint", &DhRow::joint, "joint name; '' for joint<i>")
      .def_readwrite("type", &DhRow::type, "revolute, continuous or prismatic")
      .def_readwrite("a", &DhRow::a, "m")
      .def_readwrite("alpha", &DhRow::alpha, "rad")
      .def_readwrite("d", &DhRow::d, "m (offset of q for prismatic rows)")
      .def_readwrite("theta", &DhRow::theta, "rad (offset of q for revolute rows)")
      .def_readwrite("lower", &DhRow::lower, "limit of q, rad or m")
      .def_readwrite("upper", &DhRow::upper, "limit of q, rad or m");

  py::class_<DhTable>(m, "DhTable", "A whole DH arm: rows from the base, and the tool frame")
      .def(py::init(
               [](const py::kwargs& kwargs) { return with_fields(DhTable{}, kwargs, "DhTable"); }),
           "Defaults (standard convention, no rows), with keywords overriding fields")
      .def_readwrite("name", &DhTable::name, "the model's name")
      .def_readwrite("convention", &DhTable::convention, "a DhConvention")
      .def_readwrite("rows", &DhTable::rows, "list of DhRow (assign a whole list)")
      .def_property(
          "T_last_tool", [](const DhTable& t) { return Pose{t.T_last_tool}; },
          [](DhTable& t, PoseArg T) { t.T_last_tool = pose_arg(T, "DhTable.T_last_tool"); },
          "tool frame in link<N>, m")
      .def_readwrite("parameters", &DhTable::parameters, "list of Parameter (SI)");

  m.def(
      "dh_link_transform",
      [](DhConvention convention, const DhRow& row, double q) {
        require_finite(Eigen::Matrix<double, 1, 1>(q), "dh_link_transform q");
        return Pose{dh_link_transform(convention, row, q)};
      },
      py::arg("convention"), py::arg("row"), py::arg("q"),
      "A_i = T_link{i-1}_link{i} of one row at joint value q (rad or m)");
  m.def("make_dh_model", &make_dh_model, py::arg("table"), "The Model of a DH table");
  m.def("parse_dh_table", &parse_dh_table, py::arg("text"), py::arg("source_name") = "<string>",
        "DhTable of text in the DH file format of docs/models.md");
  m.def("read_dh_file", &read_dh_file, py::arg("path"), "DhTable of a DH file");
  m.def("load_dh_file", &load_dh_file, py::arg("path"), "Model of a DH file");
  m.def("load_dh_string", &load_dh_string, py::arg("text"), py::arg("source_name") = "<string>",
        "Model of DH text");
}

}  // namespace

void bind_io(py::module_& m) {
  bind_urdf(m);
  bind_dh(m);
}

}  // namespace armkin::python
