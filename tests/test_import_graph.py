"""The package's import graph: no circle among module-level imports, and the layers point one way:
primitives and planning never import the simulator (what they know of a scene comes from dsl/)."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "clasp_cli"


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(path: Path, top_level_only: bool) -> set[str]:
    """clasp_cli modules `path` imports (module level only, or anywhere, function bodies included)."""
    tree = ast.parse(path.read_text())
    nodes = tree.body if top_level_only else list(ast.walk(tree))
    found: set[str] = set()
    for node in nodes:
        if isinstance(node, ast.If) and top_level_only:  # `if TYPE_CHECKING:` blocks are not imports
            continue
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("clasp_cli")}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("clasp_cli"):
            found.add(node.module)
    return found


MODULES = {module_name(p): p for p in PACKAGE.rglob("*.py")}


def resolve(name: str) -> str | None:
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def test_no_import_circle_among_module_level_imports():
    graph = {m: {r for i in imports(p, True) if (r := resolve(i)) and r != m} for m, p in MODULES.items()}
    # a package's __init__ importing its own submodules is how packages re-export: not a circle
    graph = {m: {d for d in deps if not (m and d.startswith(m + "."))} for m, deps in graph.items()}
    seen: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> None:
        seen[m] = 1
        stack.append(m)
        for d in sorted(graph.get(m, ())):
            if seen.get(d) == 1:
                raise AssertionError("import circle: " + " -> ".join(stack[stack.index(d) :] + [d]))
            if d not in seen:
                visit(d)
        stack.pop()
        seen[m] = 2

    for m in sorted(graph):
        if m not in seen:
            visit(m)


def test_primitives_and_planning_never_import_the_simulator():
    offenders = [
        f"{m} imports {i}"
        for m, p in MODULES.items()
        if m.startswith(("clasp_cli.primitives", "clasp_cli.planning"))
        for i in imports(p, top_level_only=False)
        if i.startswith("clasp_cli.sim")
    ]
    assert offenders == []


def test_the_graph_test_sees_imports():
    assert "clasp_cli.dsl.models" in imports(MODULES["clasp_cli.dsl.checker"], True)


SIMULATOR = ("clasp_cli.sim.scene", "clasp_cli.sim.worker", "clasp_cli.sim.physics",
             "clasp_cli.sim.backends", "clasp_cli.sim.pybullet_physics", "clasp_cli.sim.mujoco_physics",
             "clasp_cli.sim.render")  # fmt: skip


def test_the_robot_path_never_imports_the_cloth_simulator():
    """`clasp execute` runs with no simulator: nothing in clasp_cli/robot/ (or the command) imports the
    cloth world, not even inside a function (the camera model, sim/camera.py, is plain geometry)."""
    robot = [m for m in MODULES if m.startswith("clasp_cli.robot")] + ["clasp_cli.commands.execute"]
    for module in robot:
        reached = {resolve(i) for i in imports(MODULES[module], top_level_only=False)}
        assert not reached & set(SIMULATOR), f"{module} imports {sorted(reached & set(SIMULATOR))}"
