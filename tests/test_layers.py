"""The package's layers (README "Layout"): a lower layer never imports a higher one, and no import cycles.

Layers, lowest first: util, model, symbolic, proofs, simulation, claims, report, cli.  Every import is
counted, also the ones inside functions, since a lazy import is still a dependency.
"""

from __future__ import annotations

import ast
import importlib
import pkgutil
from pathlib import Path

import pytest

import omniproof

LAYERS = ("util", "model", "symbolic", "proofs", "simulation", "claims", "report", "cli")
PKG = Path(omniproof.__file__).parent


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(PKG.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _imports(name: str, path: Path) -> set[str]:
    """Absolute omniproof module names that module ``name`` imports (anywhere in its body)."""
    is_pkg = path.name == "__init__.py"
    package = name if is_pkg else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.split(".")[0] == "omniproof"}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "omniproof":
                continue
            found.add(target)
            for alias in node.names:  # ``from . import chain`` imports a module
                found.add(f"{target}.{alias.name}")
    mods = _modules()
    return {m for m in found if m in mods and m != name}


def layer_of(module: str) -> int | None:
    """Index in LAYERS of the subpackage that holds ``module`` (None for the top-level package).

    ``omniproof.__main__`` (``python -m omniproof``) is the command line, so it counts as the cli layer.
    """
    parts = module.split(".")
    if parts[1:] == ["__main__"]:
        return LAYERS.index("cli")
    if len(parts) < 2 or parts[1] not in LAYERS:
        return None
    return LAYERS.index(parts[1])


def upward_imports(graph: dict[str, set[str]]) -> list[str]:
    """Every edge ``a -> b`` of the import graph where b's layer is above a's."""
    bad = []
    for src, targets in graph.items():
        ls = layer_of(src)
        if ls is None:
            continue
        for dst in targets:
            ld = layer_of(dst)
            if ld is None:
                bad.append(f"{src} imports the top-level package {dst}")
            elif ld > ls:
                bad.append(f"{src} ({LAYERS[ls]}) imports {dst} ({LAYERS[ld]})")
    return sorted(bad)


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle as a list of modules, or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(n: str) -> list[str] | None:
        state[n] = 1
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            if state.get(m) == 1:
                return stack[stack.index(m) :] + [m]
            if m not in state and (c := visit(m)):
                return c
        stack.pop()
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state and (c := visit(n)):
            return c
    return None


def _graph() -> dict[str, set[str]]:
    # A package's __init__ is imported with each of its submodules; that is not a dependency of the
    # submodule on its siblings, so edges into one's own parent package are dropped.
    g = {}
    for name, path in _modules().items():
        g[name] = {t for t in _imports(name, path) if not name.startswith(t + ".")}
    return g


def test_every_module_belongs_to_a_layer():
    stray = [m for m in _modules() if m != "omniproof" and layer_of(m) is None]
    assert not stray, f"modules outside the layer subpackages: {stray}"


def test_no_layer_imports_a_higher_layer():
    """README "Layout": util < model < symbolic < proofs < simulation < claims < report < cli."""
    assert upward_imports(_graph()) == []


def test_the_check_sees_an_upward_import():
    """The check can fail: a model module that imports the claims layer is reported."""
    g = {"omniproof.model.controller": {"omniproof.claims.sec4"}, "omniproof.claims.sec4": set()}
    assert upward_imports(g) == ["omniproof.model.controller (model) imports omniproof.claims.sec4 (claims)"]


def test_python_m_omniproof_is_the_cli_layer():
    assert layer_of("omniproof.__main__") == LAYERS.index("cli")
    assert "omniproof.__main__" in _modules()


def test_no_import_cycles():
    assert find_cycle(_graph()) is None


def test_the_cycle_check_finds_a_cycle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]


@pytest.mark.parametrize("layer", LAYERS)
def test_each_layer_says_what_it_holds_and_may_import(layer):
    mod = importlib.import_module(f"omniproof.{layer}")
    doc = mod.__doc__ or ""
    assert f"Layer {LAYERS.index(layer)}" in doc and "May import" in doc, layer


def test_every_module_has_a_docstring_and_all():
    missing = []
    for info in pkgutil.walk_packages(omniproof.__path__, "omniproof."):
        mod = importlib.import_module(info.name)
        if not (mod.__doc__ or "").strip() or not hasattr(mod, "__all__"):
            missing.append(info.name)
    assert missing == []


def test_top_level_names_are_kept():
    """Every public name of ``import omniproof as op`` before the layering is still there."""
    names = (
        "SEC4 SimResult SinusoidReference TrackingErrors check_feasible error_dynamics initial_errors kt_sec4 "
        "random_reference sec4_reference simulate tracking_errors ControlResult ETAS ReferenceCheck body_to_world "
        "check_eta check_reference control control_eq9 fast_mode get_eta kt_alpha_inside kt_closed_form "
        "kt_from_bound lyapunov octahedron_load octahedron_vertices require_reference rotation set_fast_mode sinc "
        "wheel_matrix wheel_speeds"
    ).split()
    assert [n for n in names if not hasattr(omniproof, n)] == []
    assert set(names) <= set(omniproof.__all__)
