"""Signatures, docstrings and the type stub: every public function has an inspect.signature and a
typed docstring, and armkin/_armkin.pyi (installed next to the module, with py.typed) names every
public name of the module and every public attribute of each class, as make_stub.py writes it."""

import ast
import importlib.util
import inspect
import pathlib
import pydoc

import pytest

import armkin
import armkin._armkin as extension
from conftest import REPO_ROOT

PACKAGE_SOURCE = REPO_ROOT / "python" / "armkin"
PACKAGE_BUILT = pathlib.Path(armkin.__file__).parent


def pybind_functions():
    """(qualified name, function) of every function and method the extension defines."""
    for name, value in vars(extension).items():
        if name.startswith("_"):
            continue
        if isinstance(value, type) and value.__module__ == "armkin._armkin":
            for attr, member in vars(value).items():
                if type(member).__name__ == "instancemethod" or isinstance(member, staticmethod):
                    yield f"{name}.{attr}", getattr(value, attr)
        elif type(value).__name__ == "builtin_function_or_method":
            yield name, value


FUNCTIONS = sorted(pybind_functions())


@pytest.mark.parametrize("name, function", FUNCTIONS, ids=[n for n, _ in FUNCTIONS])
def test_every_function_has_a_signature_and_a_typed_docstring(name, function):
    signature = inspect.signature(function)  # raised ValueError before the text signatures
    parameters = [p for p in signature.parameters if p != "self"]
    assert not any(p.startswith("arg") and p[3:].isdigit() for p in parameters), (
        f"{name}: unnamed parameters {parameters}: give them py::arg")
    doc = function.__doc__
    if not name.rsplit(".", 1)[-1].startswith("__"):  # ours, not pybind11's enum/pickle methods
        assert "handle" not in doc.splitlines()[0], f"{name}: untyped parameter in {doc!r}"
        # A sentence beyond the signature line (units, frames, what comes back).
        assert len(doc.strip().splitlines()) >= 3, f"{name} has no docstring: {doc!r}"


def test_robot_ik_names_its_parameters_types_and_units():
    sig = inspect.signature(armkin.Robot.ik)
    assert list(sig.parameters) == ["self", "target", "seed", "all", "lock"]
    assert sig.parameters["seed"].default is None and sig.parameters["all"].default is False
    assert list(inspect.signature(armkin.robots.rrp().ik).parameters) == [
        "target", "seed", "all", "lock"]
    assert "lock: dict[str, float] | None = None" in armkin.Robot.ik.__doc__
    assert list(inspect.signature(armkin.Robot).parameters) == ["model", "tool", "ik_options"]
    text = armkin.Robot.ik.__doc__
    assert "target: numpy.ndarray[numpy.float64[3]] | numpy.ndarray[numpy.float64[4, 4]]" in text
    assert "seed: numpy.ndarray[numpy.float64[dof]] | None = None" in text
    assert "(m)" in text and "root frame" in text
    shown = pydoc.render_doc(armkin.Robot.ik, renderer=pydoc.plaintext)  # what help() prints
    assert "ik(self, target, seed=None, all=False, lock=None)" in shown
    assert "target: numpy.ndarray[numpy.float64[3]]" in shown and "(m)" in shown
    fk = inspect.signature(armkin.Robot.fk)
    assert str(fk) == "(self, q, frame=None, relative_to=None)"
    assert "q: numpy.ndarray[numpy.float64[dof]]" in armkin.Robot.fk.__doc__
    assert str(inspect.signature(armkin.JointTrajectory)).startswith(
        "(waypoints, velocity, acceleration, jerk=inf,")


def stub_tree():
    return ast.parse((PACKAGE_SOURCE / "_armkin.pyi").read_text())


def defined_names(body):
    names = set()
    for node in body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets)
    return names


def test_the_stub_covers_every_public_name_and_attribute():
    tree = stub_tree()
    top = defined_names(tree.body)
    public = {n for n in dir(extension) if not n.startswith("_")}
    assert public - top == set(), "missing from _armkin.pyi: rerun python/tools/make_stub.py"
    assert top - public - {"__version__"} == set(), "in _armkin.pyi but not in the module"
    classes = {node.name: node for node in tree.body if isinstance(node, ast.ClassDef)}
    for name, node in classes.items():
        cls = getattr(extension, name)
        members = {a for a in vars(cls) if not a.startswith("_")}
        if issubclass(cls, BaseException):
            continue
        missing = members - defined_names(node.body)
        assert missing == set(), f"{name}: {missing} missing from _armkin.pyi"
    # Every public name of the package: from the extension's stub or a typed .py of the package.
    package_sources = " ".join(p.read_text() for p in PACKAGE_SOURCE.glob("*.py"))
    for name in armkin.__all__:
        assert name in top or f"def {name}(" in package_sources or name in ("robots", "units"), name


def test_the_stub_is_what_make_stub_writes():
    spec = importlib.util.spec_from_file_location(
        "make_stub", REPO_ROOT / "python" / "tools" / "make_stub.py")
    make_stub = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_stub)
    assert make_stub.stub_text(extension) == (PACKAGE_SOURCE / "_armkin.pyi").read_text(), (
        "the bindings changed: rerun PYTHONPATH=build/python python3 python/tools/make_stub.py")


def test_the_stub_and_py_typed_ship_next_to_the_module():
    for name in ("_armkin.pyi", "py.typed", "__init__.py"):
        assert (PACKAGE_BUILT / name).is_file(), f"{name} is not next to {armkin.__file__}"
    assert (PACKAGE_BUILT / "_armkin.pyi").read_text() == (PACKAGE_SOURCE / "_armkin.pyi").read_text()
    compile((PACKAGE_SOURCE / "_armkin.pyi").read_text(), "_armkin.pyi", "exec")  # valid Python
