"""Property tests: round trips between the surface forms, and no input ever raises an unexpected error."""

from __future__ import annotations

import string

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from clasp_cli.dsl.diagnostics import DslError, Source
from clasp_cli.dsl.files import parse_plan_source, validate_path
from clasp_cli.dsl.models import ArmArg, BetweenArg, KeypointArg, NumberArg, Plan, ReceptacleArg, Step
from clasp_cli.dsl.plan_text import parse_plan_text, plan_to_text
from clasp_cli.dsl.plan_yaml import parse_plan_yaml, plan_to_yaml
from clasp_cli.garments.ontology import DESCRIPTORS

descriptor_text = (
    st.text(alphabet=string.ascii_lowercase + " -", min_size=1, max_size=12)
    .map(str.strip)
    .filter(lambda s: s and s not in ("hanger", "box", "left", "right"))
)


@st.composite
def plans(draw) -> Plan:
    garment = draw(st.sampled_from(sorted(DESCRIPTORS)))
    names = st.sampled_from(DESCRIPTORS[garment]) | descriptor_text
    fraction = st.floats(0, 1, allow_nan=False)
    point = names.map(lambda n: KeypointArg(name=n)) | st.builds(
        lambda a, b, f: BetweenArg(start=a, end=b, fraction=f), names, names, fraction
    )
    target = point | st.sampled_from(["hanger", "box"]).map(lambda n: ReceptacleArg(name=n))
    step = st.one_of(
        st.lists(point, min_size=1, max_size=2).map(lambda a: Step(primitive="grasp", args=a)),
        st.lists(target, min_size=1, max_size=2).map(lambda a: Step(primitive="moveto", args=a)),
        st.lists(point, max_size=3).map(lambda a: Step(primitive="press", args=a)),
        st.lists(st.sampled_from(["left", "right"]).map(lambda n: ArmArg(name=n)), max_size=1).map(
            lambda a: Step(primitive="release", args=a)
        ),
        st.floats(-360, 360, allow_nan=False).map(
            lambda v: Step(primitive="rotate", args=[NumberArg(value=v)])
        ),
        st.just(Step(primitive="pull")),
    )
    instruction = draw(st.none() | st.text(alphabet=string.ascii_letters + " ,.:'-", max_size=40))
    return Plan(garment=garment, instruction=instruction, steps=draw(st.lists(step, max_size=8)))


@given(plans())
@settings(max_examples=200, suppress_health_check=[HealthCheck.too_slow])
def test_text_yaml_round_trip_is_identity(plan: Plan):
    text = plan_to_text(plan)
    from_text = parse_plan_text(text)
    from_yaml = parse_plan_yaml(plan_to_yaml(from_text))
    assert from_text == plan
    assert from_yaml == plan
    assert plan_to_text(from_yaml) == text


def _never_crashes(text: str, name: str) -> None:
    try:
        parse_plan_source(Source(text, name))
    except DslError as exc:
        assert exc.diagnostics and all(d.message for d in exc.diagnostics)


@given(st.text(max_size=300))
@settings(max_examples=300)
def test_arbitrary_text_gives_diagnostics_not_tracebacks(text: str):
    _never_crashes(text, "fuzz.clasp")
    _never_crashes(text, "fuzz.yaml")


yaml_fragments = st.sampled_from(
    [
        "garment: towel\n",
        "steps:\n",
        "  - grasp: [top left]\n",
        "  - release\n",
        "- ",
        ": ",
        "[",
        "]",
        "{",
        "}",
        "!!python/object:os.system",
        "&a [1]",
        "*a",
        "'",
        '"',
        "\t",
        "between: [a, b, 2]",
        "  - moveto: ",
        "\n",
        "~",
        "  - rotate: [nan]\n",
        "  - rotate: [.inf]\n",
        "%YAML 1.1\n",
        "--- \n",
        "? x\n",
    ]
)


@given(st.lists(yaml_fragments, max_size=20).map("".join))
@settings(max_examples=300)
def test_yaml_like_garbage_gives_diagnostics(text: str):
    _never_crashes(text, "fuzz.yaml")


@given(st.binary(max_size=200))
@settings(max_examples=100)
def test_binary_files_give_diagnostics(tmp_path_factory, data: bytes):
    path = tmp_path_factory.mktemp("bin") / "plan.yaml"
    path.write_bytes(data)
    for diag in validate_path(path):
        assert diag.message


def test_deep_nesting_and_alias_bombs(tmp_path):
    deep = tmp_path / "deep.yaml"
    deep.write_text("garment: towel\nsteps: " + "[" * 5000 + "]" * 5000 + "\n")
    assert validate_path(deep)[0].is_error
    bomb = tmp_path / "bomb.yaml"
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 9)]
    bomb.write_text("\n".join(lines) + "\ngarment: towel\nsteps: *a8\n")
    (diag,) = validate_path(bomb)
    assert diag.code == "too-large"
    huge = tmp_path / "huge.clasp"
    huge.write_text("garment towel\n" + 'grasp("top left")\nrelease()\n' * 120_000)
    assert validate_path(huge)[0].code == "too-large"


def test_non_finite_yaml_numbers_are_diagnostics_with_a_place():
    """Found by the fuzz test above: `.inf` reached the model and raised a bare ValidationError."""
    import pytest

    for number in (".inf", "-.inf", ".nan", str(10**400)):
        text = f"garment: towel\nsteps:\n  - grasp: [top left]\n  - rotate: [{number}]\n  - release: []\n"
        with pytest.raises(DslError) as caught:
            parse_plan_source(Source(text, "odd.yaml"))
        (problem,) = [d for d in caught.value.diagnostics if d.code == "not-finite"]
        assert problem.span.line == 4 and problem.path == "steps[1].rotate[0]"


def test_non_finite_text_numbers_are_diagnostics_with_a_place():
    import pytest

    for number in ("1e999", "9" * 400):
        text = f'garment towel\ngrasp("top left")\nrotate({number})\nrelease()\n'
        with pytest.raises(DslError) as caught:
            parse_plan_source(Source(text, "odd.clasp"))
        (problem,) = caught.value.diagnostics
        assert problem.code == "not-finite" and (problem.span.line, problem.span.column) == (3, 8)


def test_a_duplicate_yaml_key_is_an_error_at_the_second_one():
    """YAML itself keeps the last silently: a task with a second `threshold:` could never fail."""
    import pytest

    text = "garment: towel\nsteps:\n  - grasp: [top left]\n  - release: []\ngarment: tshirt\n"
    with pytest.raises(DslError) as caught:
        parse_plan_source(Source(text, "dup.yaml"))
    (problem,) = caught.value.diagnostics
    assert problem.code == "duplicate-key" and (problem.span.line, problem.span.column) == (5, 1)
    nested = "garment: towel\nsteps:\n  - moveto: {between: [a, b, 0.5], between: [c, d, 0.5]}\n"
    with pytest.raises(DslError) as caught:
        parse_plan_source(Source(nested, "dup.yaml"))
    assert (
        caught.value.diagnostics[0].code == "duplicate-key"
        and "steps[0].moveto" in caught.value.diagnostics[0].message
    )
