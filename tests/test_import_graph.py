"""The package's import graph: no import circle anywhere (module level or inside functions; `if
TYPE_CHECKING:` blocks are for type checkers, Python never runs them), and the layers point one way:
primitives and planning never import the simulator (what they know of a scene comes from dsl/)."""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "clasp_cli"
TYPE_CHECKING = ("TYPE_CHECKING", "typing.TYPE_CHECKING")  # the tests of blocks only type checkers read


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def statements(tree: ast.Module, top_level_only: bool, types: bool) -> Iterator[ast.AST]:
    """The module's statements (or all its nodes, function bodies included); `if TYPE_CHECKING:` blocks'
    only with `types`."""
    todo: list[ast.AST] = list(tree.body)
    while todo:
        node = todo.pop()
        if not types and isinstance(node, ast.If) and ast.unparse(node.test) in TYPE_CHECKING:
            continue
        yield node
        if not top_level_only:
            todo.extend(ast.iter_child_nodes(node))


def imports(path: Path, top_level_only: bool, types: bool = True) -> set[str]:
    """clasp_cli modules `path` imports (module level only, or anywhere, function bodies included), with
    or without the type checker's (`if TYPE_CHECKING:`)."""
    return imported(ast.parse(path.read_text()), top_level_only, types)


def imported(tree: ast.Module, top_level_only: bool, types: bool = True) -> set[str]:
    found: set[str] = set()
    for node in statements(tree, top_level_only, types):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("clasp_cli")}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("clasp_cli"):
            # `from package import module` imports that module, not only the package's __init__
            found |= {f"{node.module}.{a.name}" if f"{node.module}.{a.name}" in MODULES else node.module
                      for a in node.names}  # fmt: skip
    return found


MODULES = {module_name(p): p for p in PACKAGE.rglob("*.py")}


def resolve(name: str) -> str | None:
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def runtime_import_graph() -> dict[str, set[str]]:
    """Module -> the modules it imports when it runs (module level and in functions, not for types)."""
    return {
        m: {r for i in imports(p, False, types=False) if (r := resolve(i)) and r != m}
        for m, p in MODULES.items()
    }


def first_circle(graph: dict[str, set[str]]) -> list[str] | None:
    """A circle of imports (its modules, the first one again at the end), or None."""
    seen: dict[str, int] = {}  # 1: on the path being walked, 2: done
    stack: list[str] = []

    def visit(m: str) -> list[str] | None:
        seen[m] = 1
        stack.append(m)
        for d in sorted(graph.get(m, ())):
            if seen.get(d) == 1:
                return stack[stack.index(d) :] + [d]
            if d not in seen and (circle := visit(d)):
                return circle
        stack.pop()
        seen[m] = 2
        return None

    for m in sorted(graph):
        if m not in seen and (circle := visit(m)):
            return circle
    return None


def test_no_import_circle_anywhere():
    """Not at module level, and not through imports inside functions either (a deferred import that only
    breaks a circle, as PrimitiveError's did between primitives/base.py and primitives/grounding.py, now
    locate.py, still is one).
    A package's __init__ importing its own modules counts too: a module importing a name from its own
    package's __init__ while that __init__ imports it works only by import order."""
    circle = first_circle(runtime_import_graph())
    assert circle is None, "import circle: " + " -> ".join(circle or [])


def test_the_circle_finder_finds_circles():
    assert first_circle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert first_circle({"a": {"b", "c"}, "b": {"c"}, "c": set()}) is None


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
    source = (
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from clasp_cli.sim import scene\n"
        "def f():\n    from clasp_cli.planning.reading import intent\n"
    )
    tree = ast.parse(source)
    assert imported(tree, False) == {"clasp_cli.sim.scene", "clasp_cli.planning.reading.intent"}
    assert imported(tree, False, types=False) == {
        "clasp_cli.planning.reading.intent"
    }  # type-only imports never run
    assert imported(tree, True) == set()
    # a module named in `from package import module`, and an import inside a function body
    assert "clasp_cli.perception.train.distributed" in imports(MODULES["clasp_cli.commands.train"], False)
    assert "clasp_cli.primitives.locate" in imports(
        MODULES["clasp_cli.planning.embedded.point_naming"], False
    )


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
