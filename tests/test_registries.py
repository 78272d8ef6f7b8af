"""Registries read where a name is used: planners by name (clasp_cli/planning/factory.py: make_planner,
the command line's --planner choices, its help and its did-you-mean), and the primitives the planner's
rules name (the primitive registry, primitives/*.yaml and primitives/registry.py)."""

from __future__ import annotations

import subprocess
import sys
from typing import get_args

import pytest
from typer.testing import CliRunner

from clasp_cli import cli
from clasp_cli.planning import factory


def test_an_unknown_planner_is_refused_with_a_guess_and_the_choices():
    with pytest.raises(ValueError, match=r"unknown planner 'embeded'; did you mean 'embedded'\? \(choose"):
        factory.make_planner("embeded")
    assert "did you mean" not in factory.unknown_planner("zzz")


def test_a_registered_planner_is_built_by_name_with_its_options(monkeypatch):
    built = {}

    def build(**options):
        built.update(options)
        return "a planner"

    entry = factory.PlannerEntry("mine", "a test planner", build)
    monkeypatch.setitem(factory.PLANNER_FACTORIES, "mine", entry)
    assert factory.make_planner("mine", depth=3, url=None) == "a planner"
    assert built == {"depth": 3}  # None means "use the default": not passed on


def test_the_command_line_choices_and_help_come_from_the_registry():
    from clasp_cli.commands import _choices

    assert get_args(_choices.PlannerName) == factory.PLANNERS == tuple(factory.PLANNER_FACTORIES)
    for name, entry in factory.PLANNER_FACTORIES.items():
        assert f"{name}: {entry.summary}" in _choices.PLANNER_HELP
    result = CliRunner().invoke(cli.app, ["plan", "--help"], terminal_width=200)
    shown = " ".join(result.output.replace("│", " ").split())
    assert all(name in shown for name in factory.PLANNERS), shown


def test_reading_the_registry_imports_no_planner():
    code = (
        "import sys, clasp_cli.planning.factory as f; f.planner_help(); f.unknown_planner('x'); "
        "print(sorted(m for m in sys.modules if m.startswith('clasp_cli.planning.')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "['clasp_cli.planning.factory']", out.stdout


# ----- primitives: the planner names them from the registry ----------------------------------------
def test_the_planners_refusal_lists_the_primitive_registry():
    from clasp_cli.dsl.primitive_spec import default_primitives
    from clasp_cli.planning.reading.intent import parse_instruction

    (problem,) = parse_instruction("iron the towel").problems
    assert problem.endswith(f"(primitives: {', '.join(default_primitives().names())})")


def test_every_primitive_the_planning_rules_write_is_registered(repo):
    """The rules build steps by name (Step(primitive="grasp")): each such name must be a registered
    primitive with an implementation, so renaming one in the registry cannot leave a rule behind."""
    import re

    from clasp_cli.dsl.primitive_spec import default_primitives
    from clasp_cli.primitives import IMPLEMENTATIONS

    named = {
        m
        for folder in ("clasp_cli/planning", "clasp_cli/loop")
        for path in sorted((repo / folder).rglob("*.py"))
        for m in re.findall(r'primitive\s*(?:=|==|!=)\s*"([a-z_]+)"', path.read_text())
    }
    assert {"grasp", "moveto", "release"} <= named  # the scan sees the rules
    assert named <= set(default_primitives().names()) & set(IMPLEMENTATIONS), named
