"""The import layering of the package: imports point down the pipeline only.

An AST walk over ``quartercar/`` (imports inside functions count; imports
under ``if TYPE_CHECKING:`` do not) checks that no module imports a stage
above its own, and that the leaves import no stage at all.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[2] / "quartercar"

#: The stages, top first; a module may import its own stage and those below.
STAGES = ("cli", "paper", "design", "optimize", "response", "models", "road", "parameters")
#: Modules any stage may import; they import no stage (plotting: only lazily for types).
LEAVES = ("errors", "fields", "units", "results", "criteria", "io", "parallel", "plotting")
#: The package's entry points: they sit above every stage (``python -m quartercar`` runs the CLI).
ENTRY = ("__init__", "__main__")


def _stage(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[0] == "quartercar" else None


def _imports(path: Path) -> list[tuple[int, str]]:
    tree = ast.parse(path.read_text())
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for sub in ast.walk(node):
                skip.add(id(sub))
    out = []
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.append((node.lineno, node.module))
        elif isinstance(node, ast.ImportFrom) and node.level:
            raise AssertionError(f"{path}:{node.lineno}: use absolute imports")
        elif isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
    return [(n, m) for n, m in out if m.startswith("quartercar")]


def _modules() -> list[Path]:
    return sorted(PKG.rglob("*.py"))


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PKG)))
def test_imports_point_down_the_pipeline(path: Path) -> None:
    rel = path.relative_to(PKG)
    own = rel.parts[0].removesuffix(".py")
    for line, target in _imports(path):
        stage = _stage(target)
        if stage is None or stage == own or stage == "__version__":
            continue
        where = f"{rel}:{line} imports {target}"
        if own in LEAVES:
            assert stage in LEAVES and own != "errors", where
            continue
        if own in ENTRY or stage in LEAVES:
            continue
        assert own in STAGES, f"{rel} is neither a stage nor a leaf"
        assert STAGES.index(stage) > STAGES.index(own), where


def test_every_module_belongs_to_a_stage_or_is_a_leaf() -> None:
    tops = {p.relative_to(PKG).parts[0].removesuffix(".py") for p in _modules()}
    assert tops - set(ENTRY) <= set(STAGES) | set(LEAVES)
