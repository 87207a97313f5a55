"""Writes python/armkin/_armkin.pyi, the type stub of the extension module, from the built module:
the typed signature pybind11 writes as the first line of each docstring, the properties and the
enums. numpy arrays become numpy.typing.ArrayLike as arguments and NDArray as results.

    PYTHONPATH=build/python /usr/bin/python3 python/tools/make_stub.py [output]

Nothing but the standard library and the module; python/tests/test_stub.py checks that the stub
in the source tree is what this writes (so it cannot drift from the bindings).
"""

import enum
import inspect
import pathlib
import re
import sys

HEADER = '''"""Type stub of armkin._armkin (written by python/tools/make_stub.py; do not edit)."""

import enum
from typing import Any, Callable, ClassVar, Dict, List, Optional, overload

import numpy
import numpy.typing
'''

_ARRAY = re.compile(r"numpy\.ndarray\[numpy\.(float64|int8)(\[[^\]]*\])?\]")
_SKIP = {"__dict__", "__doc__", "__module__", "__weakref__", "__members__"}


def _python_type(text, argument):
    """A pybind11 type text as a stub annotation: arrays as ArrayLike (arguments) or NDArray."""
    text = text.replace("armkin._armkin.", "")
    if argument:
        text = _ARRAY.sub("numpy.typing.ArrayLike", text)
    else:
        text = _ARRAY.sub(lambda m: f"numpy.typing.NDArray[numpy.{m.group(1)}]", text)
    text = {"handle": "Any", "object": "Any", "kwargs": "Any", "args": "Any"}.get(text, text)
    if "|" in text and "[" not in text.replace("numpy.typing.NDArray[", "").replace("]", ""):
        members = [m.strip() for m in text.split("|")]
        text = " | ".join(dict.fromkeys(members))  # ArrayLike | ArrayLike -> ArrayLike
    return text


def _split_top(text):
    """Splits at the commas outside brackets and quotes."""
    parts, depth, quote, start = [], 0, None, 0
    for i, c in enumerate(text):
        if quote:
            quote = None if c == quote else quote
        elif c in "'\"":
            quote = c
        elif c in "[(":
            depth += 1
        elif c in "])":
            depth -= 1
        elif c == "," and depth == 0:
            parts.append(text[start:i].strip())
            start = i + 1
    if text[start:].strip():
        parts.append(text[start:].strip())
    return parts


def _parameter(text):
    """'q: numpy.ndarray[...] = None' -> 'q: numpy.typing.ArrayLike = ...'."""
    if text in ("*", "/"):
        return text
    name, _, rest = text.partition(":")
    annotation, has_default, _ = rest.partition(" = ")
    name = name.strip()
    if name == "self":
        return "self"
    if name.startswith("*"):
        return f"{name}: Any"
    result = f"{name}: {_python_type(annotation.strip(), True)}"
    return result + (" = ..." if has_default else "")


def _signature_lines(name, doc):
    """The 'name(params) -> result' lines of a pybind11 docstring (one per overload)."""
    pattern = re.compile(r"^(?:\d+\. )?" + re.escape(name) + r"\((.*)\) -> (.+)$")
    found = [pattern.match(line) for line in (doc or "").splitlines()]
    found = [m for m in found if m]
    if not found:  # pybind11's enum __str__ calls itself "name"
        found = [m for m in [re.match(r"^\w+\((.*)\) -> (.+)$", (doc or "").split("\n")[0])] if m]
    if len(found) > 1:  # overloads: the generic "(*args, **kwargs)" line has no result type
        found = [m for m in found if m.group(1) != "*args, **kwargs"]
    return found


def _function(name, function, indent, static=False):
    lines = []
    matches = _signature_lines(name, function.__doc__)
    for match in matches:
        params = [_parameter(p) for p in _split_top(match.group(1))]
        if indent and not static and (not params or params[0] != "self"):
            params.insert(0, "self")
        result = _python_type(match.group(2).strip(), False)
        if len(matches) > 1:
            lines.append(f"{indent}@overload")
        if static:
            lines.append(f"{indent}@staticmethod")
        lines.append(f"{indent}def {name}({', '.join(params)}) -> {result}: ...")
    if not lines:
        raise SystemExit(f"make_stub: no pybind11 signature for {name}")
    return lines


def _property_type(prop):
    first = (prop.fget.__doc__ or "").splitlines()
    match = re.match(r"^\w*\((?:self|arg0)[^)]*\) -> (.+)$", first[0] if first else "")
    return _python_type(match.group(1), False) if match else "Any"


def _class(cls):
    if issubclass(cls, enum.Enum):
        base = "enum.IntEnum" if issubclass(cls, int) else "enum.Enum"
        body = [f"    {m.name} = {m.value}" for m in cls]
        return [f"class {cls.__name__}({base}):"] + body
    if issubclass(cls, BaseException):
        return [f"class {cls.__name__}({cls.__base__.__name__}): ..."]
    lines = [f"class {cls.__name__}:"]
    static = {n for n, v in cls.__dict__.items() if isinstance(v, staticmethod)}
    is_enum = "__members__" in cls.__dict__
    for name, value in sorted(cls.__dict__.items()):
        if name in _SKIP or (name.startswith("_") and not name.startswith("__")):
            continue
        if is_enum and isinstance(value, cls):
            lines.append(f"    {name}: ClassVar[{cls.__name__}]")
        elif type(value).__name__ == "pybind11_static_property":
            lines.append(f"    {name}: ClassVar[{_property_type(value)}]")
        elif isinstance(value, property):
            kind = _property_type(value)
            if value.fset is None:
                lines += ["    @property", f"    def {name}(self) -> {kind}: ..."]
            else:
                lines.append(f"    {name}: {kind}")
        elif isinstance(value, staticmethod) or type(value).__name__ == "instancemethod":
            lines += _function(name, getattr(cls, name), "    ", static=name in static)
    return lines if len(lines) > 1 else [lines[0] + " ..."]


def stub_text(module):
    """The whole stub of `module` (armkin._armkin) as text."""
    out = [HEADER]
    values = []
    for name in sorted(vars(module)):
        value = getattr(module, name)
        if name.startswith("_") and name != "__version__":
            continue
        if isinstance(value, type):
            out.append("\n".join(_class(value)) + "\n")
        elif callable(value):
            out.append("\n".join(_function(name, value, "")) + "\n")
        elif not inspect.ismodule(value):
            values.append(f"{name}: {type(value).__name__}")
    return "\n".join(out + ["\n".join(values) + "\n"])


def main():
    import armkin._armkin as extension

    default = pathlib.Path(__file__).resolve().parents[1] / "armkin" / "_armkin.pyi"
    path = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else default
    path.write_text(stub_text(extension))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
