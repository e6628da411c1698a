"""Meta-tests of the public surface: units of every result field, documented
parameters of every public function."""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import pkgutil
import re
import typing

import pytest

import quartercar
from quartercar.results import Result
from quartercar.units import UNITS

SUBPACKAGES = [
    "quartercar",
    *(f"quartercar.{m.name}" for m in pkgutil.iter_modules(quartercar.__path__) if m.ispkg),
]


def _all_modules() -> list:
    mods = []
    for info in pkgutil.walk_packages(quartercar.__path__, "quartercar."):
        if info.name.endswith("__main__"):
            continue
        mods.append(importlib.import_module(info.name))
    return mods


def _result_classes() -> list[type]:
    seen = {}
    for mod in _all_modules():
        for obj in vars(mod).values():
            if isinstance(obj, type) and issubclass(obj, Result) and obj is not Result:
                seen[f"{obj.__module__}.{obj.__qualname__}"] = obj
    return [seen[k] for k in sorted(seen)]


def _public_functions() -> list:
    out = {}
    for name in SUBPACKAGES:
        mod = importlib.import_module(name)
        for attr in getattr(mod, "__all__", []):
            obj = getattr(mod, attr)
            if inspect.isfunction(obj):
                out[f"{obj.__module__}.{obj.__qualname__}"] = obj
            elif inspect.isclass(obj) and obj.__module__.startswith("quartercar"):
                out[f"{obj.__module__}.{obj.__qualname__}"] = obj
    return [out[k] for k in sorted(out)]


def test_there_are_results_to_check() -> None:
    names = {c.__name__ for c in _result_classes()}
    assert {"SweepResult", "Optimum", "SimulationResult", "Sensitivity"} <= names


@pytest.mark.parametrize("cls", _result_classes(), ids=lambda c: c.__name__)
def test_every_float_field_of_a_result_has_a_unit(cls: type) -> None:
    hints = typing.get_type_hints(cls)
    missing = [
        f.name
        for f in dataclasses.fields(cls)
        if re.search(r"float|ndarray", str(hints[f.name])) and f.name not in UNITS
    ]
    assert not missing, f"{cls.__name__}: no unit in UNITS for {missing}"


def _documented(doc: str) -> set[str]:
    """Names listed in a numpydoc Parameters section (``a, b : type`` too)."""
    m = re.search(r"Parameters\n\s*-+\n(.*?)(\n\s*\n\s*[A-Z][a-z]+\n\s*-+\n|\Z)", doc, re.S)
    if not m:
        return set()
    names = set()
    for line in m.group(1).splitlines():
        head = re.match(r"\s{0,8}(\*{0,2}[A-Za-z_][\w, *]*?)\s*(:|$)", line)
        if head and not line.startswith(" " * 9):
            names |= {n.strip() for n in head.group(1).split(",")}
    return names


@pytest.mark.parametrize("obj", _public_functions(), ids=lambda o: o.__qualname__)
def test_every_public_function_documents_its_parameters(obj) -> None:
    target = obj.__init__ if inspect.isclass(obj) else obj
    doc = inspect.getdoc(obj) or ""
    if inspect.isclass(obj) and (
        dataclasses.is_dataclass(obj)  # fields documented as Attributes or Parameters
        or issubclass(obj, BaseException)  # exceptions take a message
        or getattr(obj, "_is_protocol", False)  # protocols document their members
    ):
        return
    params = [
        p.name
        for p in inspect.signature(target).parameters.values()
        if p.name not in ("self", "cls")
    ]
    params = [
        ("**" if p.kind is p.VAR_KEYWORD else "") + p.name
        for p in inspect.signature(target).parameters.values()
        if p.name in params
    ]
    if not params:
        return
    undocumented = [p for p in params if p not in _documented(doc)]
    assert not undocumented, f"{obj.__qualname__} does not document {undocumented}"
