"""The package's layout holds: dependencies run one way (scene <- io <- gpu, reference
<- editor, bench, api <- cli), no import cycles anywhere (lazy imports inside functions
included), no module over 500 lines, each subpackage says what it holds and may import, io/
has one room per format importing one way, and the doors api/ and bench/ re-export modules
of one job each.
docs/architecture.md describes the same layers."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parent.parent / "lighteditor"
MAX_LINES = 500

# A group (the first name under lighteditor) may import only groups of a lower layer, or
# itself. Groups of one layer are siblings and never import each other: gpu and
# reference stay independent (the check must not share the code it checks), as do the
# three doors editor, bench and api. io sits under gpu and reference: both read models;
# placement (picking, the placement tools) sits on gpu for the model's BVH (numpy only).
# footprints (each light's visible footprint, the audit) sits on gpu: it draws each light alone.
LAYERS = {"scene": 0, "progress": 0, "color": 0.5, "io": 1, "gpu": 2, "reference": 2, "placement": 2.5, "footprints": 2.5, "editor": 3, "bench": 3,
          "api": 3, "cli": 4, "__main__": 5, "": 5}


# io/ has one room per format; a room imports what the formats share (io/*.py), itself, and the
# rooms named here: glTF and USD carry IES profiles, and a USD stage reuses glTF's instance
# placement, PBR mapping and scene finishing. Never the other way.
ROOMS = {"gltf": {"ies"}, "usd": {"gltf", "ies"}, "obj": set(), "ies": set()}


def module_name(path: Path) -> str:
    parts = ["lighteditor", *path.relative_to(PKG).with_suffix("").parts]
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(PKG.rglob("*.py"))}


def imports_of(path: Path, known: set[str]) -> set[str]:
    """Every lighteditor module ``path`` imports, at the top or inside a function (a name
    imported from a package that is itself a module counts as that module)."""
    mod = module_name(path)
    package = mod if path.name == "__init__.py" else mod.rsplit(".", 1)[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            # ``from pkg import mod`` imports the module; ``from mod import name``, the module
            targets = [f"{target}.{a.name}" if f"{target}.{a.name}" in known else target for a in node.names]
        else:
            continue
        for t in targets:
            while t and t not in known:
                t = t.rpartition(".")[0]
            if t and t != mod:
                out.add(t)
    return out


def graph() -> dict[str, set[str]]:
    mods = modules()
    known = set(mods)
    return {m: imports_of(p, known) for m, p in mods.items()}


def group(mod: str) -> str:
    parts = mod.split(".")
    return parts[1] if len(parts) > 1 else ""


def against_layers(g: dict[str, set[str]]) -> list[str]:
    bad = []
    for a, targets in g.items():
        for b in targets:
            ga, gb = group(a), group(b)
            if ga == gb:
                continue
            if gb == "" and a.startswith("lighteditor."):
                # ``from lighteditor import __version__``: the package's own metadata, no module
                continue
            if LAYERS[ga] <= LAYERS[gb]:
                bad.append(f"{a} imports {b} ({ga} may not import {gb})")
    return sorted(bad)


def cycles(g: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan), or self-loops."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(g.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1 or v in g.get(v, ()):
                out.append(sorted(comp))

    for v in sorted(g):
        if v not in index:
            visit(v)
    return out


def test_every_group_has_a_layer():
    assert {group(m) for m in modules()} <= set(LAYERS)


def test_dependencies_run_one_way():
    assert against_layers(graph()) == []


def test_no_import_cycles():
    assert cycles(graph()) == []


def test_the_checks_can_fail():
    """The checker sees what it is for: a back edge, a sibling edge, a cycle."""
    g = {"lighteditor.scene.lights": {"lighteditor.gpu.packing"},
         "lighteditor.gpu.packing": {"lighteditor.reference.plane"},
         "lighteditor.reference.plane": {"lighteditor.scene.lights"}}
    bad = against_layers(g)
    assert any("scene may not import gpu" in b for b in bad)
    assert any("gpu may not import reference" in b for b in bad)
    assert cycles(g) == [sorted(g)]
    real = graph()
    assert "lighteditor.gpu.geometry" in real["lighteditor.gpu.renderer"]     # lazy ones too:
    assert "lighteditor.gpu.relight" in real["lighteditor.gpu.renderer"]       # inside a method


@pytest.mark.parametrize("path", sorted(PKG.rglob("*.py")), ids=lambda p: str(p.relative_to(PKG)))
def test_no_module_over_500_lines(path):
    n = len(path.read_text(encoding="utf-8").splitlines())
    assert n <= MAX_LINES, f"{path.relative_to(PKG)}: {n} lines (split it by concern)"


@pytest.mark.parametrize("sub", sorted(p.parent.name for p in PKG.glob("*/__init__.py")))
def test_each_subpackage_says_what_it_holds_and_may_import(sub):
    doc = ast.get_docstring(ast.parse((PKG / sub / "__init__.py").read_text(encoding="utf-8")))
    assert doc and "May import" in doc, f"lighteditor/{sub}/__init__.py needs its docstring"


def test_every_subpackage_is_installed():
    """pyproject.toml lists each package folder, so `pip install .` ships every module."""
    import tomllib

    listed = set(tomllib.loads((PKG.parent / "pyproject.toml").read_text(encoding="utf-8"))
                 ["tool"]["setuptools"]["packages"])
    folders = {module_name(p) for p in PKG.rglob("__init__.py")}
    assert folders - listed == set()


def room(mod: str) -> str | None:
    """The io format room of a module (``lighteditor.io.gltf.mesh`` -> "gltf"), or None."""
    parts = mod.split(".")
    return parts[2] if len(parts) > 3 and parts[1] == "io" else None


def against_rooms(g: dict[str, set[str]]) -> list[str]:
    bad = []
    for a, targets in g.items():
        ra = room(a)
        for b in targets:
            rb = room(b)
            if ra is not None and rb is not None and rb != ra and rb not in ROOMS[ra]:
                bad.append(f"{a} imports {b} (io/{ra} may not import io/{rb})")
    return sorted(bad)


def test_io_has_a_room_per_format():
    """Each format its own subpackage (named in ROOMS), the modules beside them shared: no
    format prefix is left on a flat module of io/ (a prefix is a folder waiting to happen)."""
    rooms = {p.parent.name for p in (PKG / "io").glob("*/__init__.py")}
    assert rooms == set(ROOMS)
    flat = [p.stem for p in (PKG / "io").glob("*.py") if p.stem != "__init__"]
    prefixed = [m for m in flat if m.split("_")[0] in ROOMS]
    assert prefixed == [], f"io/{prefixed}: move into its format's room"
    for r in rooms:
        for p in (PKG / "io" / r).glob("*.py"):
            assert not p.stem.startswith(r + "_"), f"io/{r}/{p.name}: name it for its job, not its format"


def test_format_rooms_import_one_way():
    assert against_rooms(graph()) == []
    fake = {"lighteditor.io.gltf.mesh": {"lighteditor.io.usd.stage"},
            "lighteditor.io.obj.mesh": {"lighteditor.io.gltf.mesh", "lighteditor.io.models"}}
    assert against_rooms(fake) == ["lighteditor.io.gltf.mesh imports lighteditor.io.usd.stage "
                                   "(io/gltf may not import io/usd)",
                                   "lighteditor.io.obj.mesh imports lighteditor.io.gltf.mesh "
                                   "(io/obj may not import io/gltf)"]
    real = graph()
    assert "lighteditor.io.gltf.mesh" in real["lighteditor.io.usd.mesh"]        # what USD reuses


@pytest.mark.parametrize("door", ["api", "bench"])
def test_doors_init_only_reexports(door):
    """api/ and bench/: one module per job; their __init__ defines nothing, it re-exports."""
    tree = ast.parse((PKG / door / "__init__.py").read_text(encoding="utf-8"))
    defined = [n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef))]
    assert defined == []
    names = {a.asname or a.name for n in tree.body if isinstance(n, ast.ImportFrom) for a in n.names}
    exported = next(n for n in tree.body if isinstance(n, ast.Assign) and n.targets[0].id == "__all__")
    assert set(ast.literal_eval(exported.value)) <= names
