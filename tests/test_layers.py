"""The package's shape: one import name (``sptoc``), and the layers as an import contract.

Layers, top to bottom (a module may import its own layer and the layers below it, never above):

    cli > reproduction > verify > simulation (plants, controllers, simulator, metrics, ...)
        > laws (generated) > data (vehicle and paper data, readings, ops, units, limits, errors)

and ``sptoc.derivations`` (SymPy, run by ``sptoc derive``, never at simulation time) may read the
data layer only. Every import in every module counts, also those inside functions: the CLI's
lazy imports are still arrows of the graph. The same graph, with the classes the registry loads
by name, has no cycle (:func:`test_no_import_cycle`).
"""

from __future__ import annotations

import ast
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
#: import prefix -> folder of the repository (pyproject's package-dir)
FOLDERS = {"sptoc": "sptoc", "sptoc.derivations": "derivations", "sptoc.verify": "verify"}

#: (layer, module prefixes), top to bottom; a module belongs to the layer of its longest prefix.
LAYERS = (
    ("cli", ("sptoc.cli",)),
    ("reproduction", ("sptoc.reproduction",)),
    ("verify", ("sptoc.verify",)),
    ("simulation", ("sptoc",)),
    ("laws", ("sptoc.laws",)),
    (
        "data",
        (
            "sptoc.vehicle",
            "sptoc.vehicles",
            "sptoc.binding",
            "sptoc.paper",
            "sptoc.readings",
            "sptoc.ops",
            "sptoc.units",
            "sptoc.limits",
            "sptoc.errors",
            "sptoc.integrator",
            "sptoc.__init__",
        ),
    ),
)
RANK = {name: len(LAYERS) - i for i, (name, _) in enumerate(LAYERS)}
DERIVATIONS = "sptoc.derivations"


def layer_of(module: str) -> str:
    best, name = -1, None
    for layer, prefixes in LAYERS:
        for p in prefixes:
            if (module == p or module.startswith(p + ".")) and len(p) > best:
                best, name = len(p), layer
    if module.startswith(DERIVATIONS):
        return "derivations"
    return name


def modules() -> dict[str, Path]:
    """Every module of the installed package: dotted name -> file."""
    out = {}
    for prefix, folder in FOLDERS.items():
        root = REPO / folder
        for path in root.rglob("*.py"):
            rel = path.relative_to(root).with_suffix("")
            parts = [p for p in rel.parts if p != "__init__"]
            name = ".".join([prefix, *parts])
            if prefix == "sptoc" and parts and parts[0] in ("derivations", "verify"):
                continue
            out[name if parts or prefix != "sptoc" else "sptoc.__init__"] = path
    return out


def _statements(tree: ast.AST, annotations: bool):
    """Every node of ``tree``; without ``annotations``, none under ``if TYPE_CHECKING:``."""
    todo = [tree]
    while todo:
        node = todo.pop()
        yield node
        if (
            not annotations
            and isinstance(node, ast.If)
            and ast.unparse(node.test).endswith("TYPE_CHECKING")
        ):
            todo.extend(node.orelse)
            continue
        todo.extend(ast.iter_child_nodes(node))


def imports(name: str, path: Path, annotations: bool = True) -> set[str]:
    """The sptoc modules ``path`` imports (absolute and relative, at any depth of the file); with
    ``annotations`` False, not those imported only for type annotations (``if TYPE_CHECKING:``).
    """
    is_pkg = path.name == "__init__.py"
    package = name if is_pkg else name.rpartition(".")[0]
    found = set()
    for node in _statements(ast.parse(path.read_text(encoding="utf-8")), annotations):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                base = ".".join([*up, base]) if base else ".".join(up)
            found.add(base)
            found.update(f"{base}.{a.name}" for a in node.names)
    return {m for m in found if m == "sptoc" or m.startswith("sptoc.")}


def _existing(mods: dict[str, Path], target: str) -> str | None:
    """The module ``target`` names (``from sptoc.x import y`` may name a function y)."""
    if target == "sptoc":
        return "sptoc.__init__"
    while target and target not in mods:
        target = target.rpartition(".")[0]
    return target or None


def graph() -> dict[str, set[str]]:
    """Module -> the modules it loads: every import statement at any depth of its file (module
    level and inside functions), and for :mod:`sptoc.registry` the module of every entry it
    loads by name on first use.

    Imports under ``if TYPE_CHECKING:`` are no arrow: Python never runs them, so they cannot
    make an import order matter, and a record and the objects it holds may name each other's
    types (``HeadingModel`` holds a ``Rudder`` whose methods take a ``HeadingModel``). The layer
    contract (:func:`test_every_import_respects_the_layers`) still counts them.

    A package's ``__init__`` runs before its submodules, so a submodule does not import its
    package by being one (``sptoc.controllers.toc`` -> ``sptoc.controllers`` is no arrow); a
    submodule that names its package (``from sptoc.controllers import X``) does, and counts."""
    from sptoc import registry

    mods = modules()
    out = {}
    for name, path in mods.items():
        targets = {_existing(mods, t) for t in imports(name, path, annotations=False)}
        out[name] = {t for t in targets if t is not None and t != name}
    entries = (*registry.PLANTS.values(), *registry.ALL_CONTROLLERS.values())
    out["sptoc.registry"] |= {e.module for e in entries}
    return out


def cycles(g: dict[str, set[str]]) -> list[list[str]]:
    """One cycle of every strongly connected component of ``g`` with more than one node, as the
    path ``[a, b, ..., a]`` (Tarjan's components, then a shortest way back to the first node)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    components = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(g.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while not comp or comp[-1] != v:
                comp.append(stack.pop())
            if len(comp) > 1:
                components.append(set(comp))

    for v in sorted(g):
        if v not in index:
            visit(v)
    found = []
    for comp in components:
        start = min(comp)
        back = {start: None}  # breadth first from start inside the component, back to start
        queue = [start]
        while queue:
            v = queue.pop(0)
            nxt = sorted(w for w in g[v] if w in comp)
            if start in nxt:
                path = [v]
                while back[path[-1]] is not None:
                    path.append(back[path[-1]])
                found.append([*reversed(path), start])
                break
            for w in nxt:
                if w not in back:
                    back[w] = v
                    queue.append(w)
    return sorted(found)


def test_the_cycle_finder_names_a_cycle():
    # a -> b -> c -> a is a cycle (d hangs off it); e -> f is not
    g = {"a": {"b"}, "b": {"c", "d"}, "c": {"a"}, "d": set(), "e": {"f"}, "f": set()}
    assert cycles(g) == [["a", "b", "c", "a"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycle():
    found = cycles(graph())
    assert not found, "import cycles:\n" + "\n".join(" -> ".join(c) for c in found)


def test_every_import_respects_the_layers():
    mods = modules()
    bad = []
    for name, path in sorted(mods.items()):
        src = layer_of(name)
        for target in sorted(imports(name, path)):
            tgt_mod = _existing(mods, target)
            if tgt_mod is None or tgt_mod == name:
                continue
            dst = layer_of(tgt_mod)
            if src == "derivations":
                ok = dst in ("derivations", "data")
            elif dst == "derivations":
                ok = src == "cli" or src == "reproduction"
            else:
                ok = RANK[dst] <= RANK[src]
            if not ok:
                bad.append(f"{name} ({src}) imports {tgt_mod} ({dst})")
    assert not bad, "layer violations:\n" + "\n".join(bad)


def test_no_module_imports_the_old_top_level_names():
    """``derivations`` and ``verify`` exist only as ``sptoc.derivations`` and ``sptoc.verify``."""
    bad = []
    for folder in ("sptoc", "derivations", "verify", "tests"):
        for path in (REPO / folder).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                names = []
                if isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and not node.level:
                    names = [node.module or ""]
                bad += [
                    f"{path.relative_to(REPO)}: {n}"
                    for n in names
                    if n.split(".")[0] in ("derivations", "verify")
                ]
    assert not bad, bad


def test_pyproject_lists_every_package_folder():
    conf = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    assert conf["package-dir"] == FOLDERS
    found = {n for n, p in modules().items() if p.name == "__init__.py"}
    found = {"sptoc" if n == "sptoc.__init__" else n for n in found}
    assert set(conf["packages"]) == found


@pytest.mark.slow
def test_only_sptoc_is_importable_from_outside_the_repository(tmp_path):
    code = (
        "import importlib.util as u; import sptoc.derivations.build as b, sptoc.verify.gap; "
        "print(u.find_spec('derivations') is None, u.find_spec('verify') is None, b.REPO)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True
    ).stdout.split()
    assert out[:2] == ["True", "True"]
    assert Path(out[2]) == REPO  # derive writes into this checkout (editable install)


@pytest.mark.slow
def test_the_wheel_holds_one_import_name(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(tmp_path), str(REPO)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    (wheel,) = tmp_path.glob("sptoc-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    top = {n.split("/")[0] for n in names}
    assert {t for t in top if not t.endswith(".dist-info")} == {"sptoc"}
    for must in (
        "sptoc/derivations/build.py",
        "sptoc/derivations/notes/wl3_model.md",
        "sptoc/verify/optimum.py",
        "sptoc/laws/toc.py",
        "sptoc/vehicles/wl3.toml",
    ):
        assert must in names, must


def test_the_repository_stands_alone():
    """No code or doc points outside the repository (the paper's working notes) or to the issue
    tracker: what the project needs from them, it states in its own docs."""
    import re

    outside = re.compile(r"\.\./shared|shared/paper|shared/DESIGN|READING-NOTES|[Ii]ssue #?\d")
    bad = []
    for path in REPO.rglob("*"):
        rel = path.relative_to(REPO)
        if rel.parts[0] in (".git", ".venv", "build") or ".egg-info" in str(rel):
            continue
        if path == Path(__file__) or not path.is_file():
            continue
        if (
            path.suffix not in (".py", ".md", ".toml", ".txt", ".cfg", ".sh", "")
            and path.name != "run"
        ):
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        bad += [f"{rel}:{i}" for i, line in enumerate(text.splitlines(), 1) if outside.search(line)]
    assert not bad, bad
