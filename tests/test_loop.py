"""The closed loop on a kinematic towel: it measures every cycle, corrects misses, retries failed grasps,
stops without progress or at its budget, records every cycle, and never reads particle state."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from loop_scene import towel

from clasp_cli.dsl.loop_policy import LoopPolicy, policy_for
from clasp_cli.dsl.plan_text import parse_plan_text
from clasp_cli.dsl.primitive_spec import default_primitives
from clasp_cli.dsl.task_library import default_tasks
from clasp_cli.episode import EpisodeSpec, run_episode
from clasp_cli.loop.cycles import split_cycles
from clasp_cli.loop.decide import LoopState, decide, note_progress
from clasp_cli.loop.measures import CycleMeasure
from clasp_cli.sim.drape import DrapeState

FOLD = 'garment towel\ngrasp("top left", "bottom left")\nmoveto("top right", "bottom right")\nrelease()\n'


def _task(task_id: str, **loop):
    loaded = default_tasks()[task_id]
    task = loaded.task.model_copy(update={"loop": LoopPolicy(**loop) if loop else None})
    return dataclasses.replace(loaded, task=task)


def _run(task_id, scene, plan=None, **loop):
    loaded = _task(task_id, **loop)
    events = scene.log
    spec = EpisodeSpec(
        task=loaded,
        instruction=loaded.task.instructions[0],
        plan=parse_plan_text(plan) if plan else None,
        variant=0,
        resolution=0.04,
    )
    result = run_episode(
        spec, on_cycle=lambda record: events.append(("cycle", record["cycle"])), make_scene=scene.built
    )
    return result


def test_a_plan_is_cut_into_grasp_to_release_cycles():
    plan = parse_plan_text(FOLD + 'grasp("top right")\nmoveto("top left")\nrelease()\n')
    cycles = split_cycles(plan.steps, default_primitives())
    assert [[s.primitive for s in c] for c in cycles] == [["grasp", "moveto", "release"]] * 2


def test_a_cycle_that_reaches_its_target_goes_on_without_correction():
    result = _run("fold-towel", towel(), FOLD, correct_misses=True)
    assert [c["kind"] for c in result.cycles] == ["plan"]
    assert max(result.cycles[0]["measure"]["target_errors"].values()) < 0.01
    assert result.loop["stopped"] == "the plan is done"


def test_a_cycle_that_misses_its_target_is_corrected():
    scene = towel(slip=np.array([0.0, 0.09, 0.0]))  # every release lands 9 cm off
    result = _run("fold-towel", scene, FOLD, correct_misses=True, max_corrections=1)
    kinds = [c["kind"] for c in result.cycles]
    assert kinds == ["plan", "correction"]
    assert result.cycles[0]["decision"]["action"] == "correct"
    assert result.loop["corrections"] == 1  # the budget: the correction missed too, but no second one


def test_misses_are_measured_but_not_corrected_where_the_policy_says_so():
    result = _run("fold-towel", towel(slip=np.array([0.0, 0.09, 0.0])), FOLD)
    assert [c["kind"] for c in result.cycles] == ["plan"]
    assert "not corrected" in result.cycles[0]["decision"]["why"]


def test_a_grasp_that_finds_no_cloth_is_retried_once():
    result = _run("fold-towel", towel(failing_grasps=1), FOLD)
    assert [c["kind"] for c in result.cycles] == ["plan", "retry"]
    assert result.cycles[0]["decision"]["action"] == "retry" and "error" in result.cycles[0]
    assert result.stage == "done"


def test_flattening_without_progress_stops():
    scene = towel(lay_out=0.0)  # the lay-out motions leave it as it is: folded in half
    for corner, onto in (
        ("top left", "top right"),
        ("bottom left", "bottom right"),
        ("left middle", "center"),
    ):
        scene.keypoints[corner] = scene.keypoints[onto] + [-0.02, 0.0, 0.0]
    result = _run("flatten-towel", scene, max_cycles=20, patience=2)
    assert result.loop["stopped"].startswith("no progress")
    assert len(result.cycles) == 2  # patience 2: two cycles without gain, then stop
    assert all(c["kind"] in ("plan", "replan") for c in result.cycles)


def test_flattening_that_keeps_progressing_stops_at_the_cycle_budget():
    scene = towel(scale=0.5, lay_out=0.03)  # a little more spread every cycle, never flat
    result = _run("flatten-towel", scene, max_cycles=4, min_progress=0.0, target_coverage=1.5)
    assert len(result.cycles) == 4 and result.loop["cycles"] == 4
    assert result.loop["stopped"] == "cycle budget spent (4)"


def test_result_record_lists_every_cycle_with_its_measure_and_decision():
    scene = towel(scale=0.5, lay_out=0.03)
    result = _run("flatten-towel", scene, max_cycles=3, min_progress=0.0, target_coverage=1.5)
    record = result.record()
    assert len(record["cycles"]) == record["loop"]["cycles"] == 3
    for cycle in record["cycles"]:
        assert cycle["steps"].startswith("grasp(") and "stretch()" in cycle["steps"]
        assert {"coverage", "progress"} <= set(cycle["measure"])
        assert cycle["decision"]["action"] in ("replan", "stop")
        assert cycle["observed"]["area_m2"] > 0


def test_the_loop_never_reads_particle_state():
    scene = towel(scale=0.5, lay_out=0.03)
    _run("flatten-towel", scene, max_cycles=3, min_progress=0.0, target_coverage=1.5)
    last_cycle = max(i for i, e in enumerate(scene.log) if e[0] == "cycle")
    reads = [i for i, e in enumerate(scene.log) if e[0] == "particles"]
    assert reads, "the success criterion reads the particles at the end"
    assert min(reads) > last_cycle


def test_open_loop_runs_the_whole_plan_without_cycles():
    loaded = _task("fold-towel")
    scene = towel()
    spec = EpisodeSpec(
        task=loaded, instruction="x", plan=parse_plan_text(FOLD), open_loop=True, resolution=0.04
    )
    result = run_episode(spec, make_scene=scene.built)
    assert result.cycles == [] and result.loop == {"mode": "open"}


@pytest.mark.parametrize(
    ("coverage", "stalled", "corrections", "action"),
    [(0.97, 0, 0, "stop"), (0.7, 2, 0, "correct"), (0.7, 2, 2, "stop"), (0.7, 1, 0, "replan")],
)
def test_until_done_decisions(coverage, stalled, corrections, action):
    """Done at the target; when progress stalls, a correction while the budget lasts, then stop."""
    policy = policy_for("flatten", patience=2, max_corrections=2)
    state = LoopState(cycles=1, stalled=stalled, corrections=corrections)
    assert decide(policy, state, CycleMeasure(coverage, 0.0), cycles_left=0).action == action


def test_an_estimate_at_the_target_is_not_done_while_the_silhouette_says_not_flat():
    """With detected keypoints the size may still be the category's typical one: a larger garment reads
    as done before it is, so a look whose silhouette is no flat garment's does not stop the loop."""
    policy = policy_for("flatten")
    state = LoopState(cycles=1)
    assert decide(policy, state, CycleMeasure(0.97, 0.1, looks_flat=False), 0).action == "replan"
    assert decide(policy, state, CycleMeasure(0.97, 0.1, looks_flat=True), 0).action == "stop"
    assert decide(policy, state, CycleMeasure(0.97, 0.1), 0).action == "stop"  # exact keypoints: not asked


def test_a_cycle_without_progress_on_a_doubted_grasp_does_not_count_toward_patience():
    """Two lay-outs in a row that gain nothing stop the loop, unless a grasp's names were doubted: then
    the perception may be why, and the loop tries again within its cycle budget."""
    policy = policy_for("flatten")  # patience 2, doubt_below 0.4
    state = LoopState(cycles=1, best_area=0.1)
    note_progress(policy, state, 0.09, 0.2, belief=0.2)
    note_progress(policy, state, 0.09, 0.2, belief=0.1)
    assert (state.stalled, state.doubted) == (0, 2)
    assert decide(policy, state, CycleMeasure(0.45, 0.0), 0).action == "replan"
    note_progress(policy, state, 0.09, 0.2, belief=0.6)  # believed, and still no gain
    note_progress(policy, state, 0.09, 0.2, belief=None)  # exact keypoints always count
    assert state.stalled == 2
    assert decide(policy, state, CycleMeasure(0.45, 0.0), 0).action == "stop"
    note_progress(policy, state, 0.15, 0.2, belief=0.1)  # progress resets the count, believed or not
    assert state.stalled == 0


def test_a_grasps_belief_is_the_lower_score_of_its_keypoints_on_the_look_it_was_planned_on():
    import numpy as np

    from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
    from clasp_cli.dsl.models import KeypointArg, Step
    from clasp_cli.loop.episode_loop import grasp_belief
    from clasp_cli.observation import Observation

    def look(scores):
        kps = {n: Keypoint(u=10.0, v=10.0, visible=True, score=s) for n, s in scores.items()}
        return Observation(
            np.zeros((4, 4)), KeypointSet(garment="towel", image_size=(4, 4), keypoints=kps), {}, None
        )

    grasp = [Step(primitive="grasp", args=[KeypointArg(name="top left"), KeypointArg(name="top right")])]
    assert grasp_belief(grasp, look({"top left": 0.7, "top right": 0.3, "bottom left": 0.1})) == 0.3
    assert grasp_belief(grasp, look({"top left": None, "top right": None})) is None  # exact keypoints
    assert grasp_belief([Step(primitive="grasp_extremes", args=[])], look({"top left": 0.2})) is None


def test_the_cycle_budget_overrides_everything():
    policy = policy_for("flatten", max_cycles=3)
    assert decide(policy, LoopState(cycles=3), CycleMeasure(0.1, 0.1), 5).action == "stop"


def test_task_files_may_override_the_family_policy():
    assert policy_for("flatten").mode == "until_done"
    assert policy_for("fold").mode == "follow" and not policy_for("fold").correct_misses
    assert policy_for("fold", LoopPolicy(correct_misses=True)).correct_misses
    assert policy_for("flatten", LoopPolicy(max_cycles=3)).mode == "until_done"  # unset fields keep defaults


def test_flat_estimate_reads_a_flat_towels_size_and_coverage_from_its_keypoints():
    from clasp_cli.loop.flat_estimate import FlatEstimate
    from clasp_cli.observation import OracleObserver

    scene = towel()  # 0.4 m square: larger than the prior, so the fit sets the scale
    estimate = FlatEstimate("towel")
    observation = OracleObserver().observe(scene)
    estimate.update(observation)
    assert estimate.fits == 1
    assert estimate.reference_area() == pytest.approx(0.16, rel=0.02)
    assert estimate.coverage(observation) == pytest.approx(1.0, abs=0.05)


def test_a_flat_towel_whose_detections_are_all_misnamed_is_sized_from_its_silhouette():
    from clasp_cli.loop.flat_estimate import FlatEstimate
    from clasp_cli.observation import OracleObserver

    truth = OracleObserver().observe(towel())  # 0.4 m square, flat
    names = list(truth.points)
    shuffled = names[3:] + names[:3]  # every keypoint reported at another one's place
    misnamed = dataclasses.replace(
        truth, points={n: np.array(truth.points[m], float) for n, m in zip(names, shuffled, strict=True)}
    )
    as_truth = FlatEstimate("towel")
    as_truth.update(misnamed)
    assert as_truth.fits == 0  # exact keypoints cannot be misnamed: the layout says the towel is not flat
    assert as_truth.looks_flat is None  # and exact keypoints are not judged by their silhouette
    detected = FlatEstimate("towel")
    detected.update(_scored(misnamed, {}))
    assert detected.fits == 1 and detected.looks_flat  # the footprint is a flat towel's, whatever the names
    assert detected.reference_area() == pytest.approx(0.16, rel=0.05)
    assert detected.coverage(truth) == pytest.approx(1.0, abs=0.05)


def test_flattening_grasps_the_visible_edge_whose_ends_lie_farthest_apart():
    from clasp_cli.observation import OracleObserver
    from clasp_cli.planning.embedded.flattening import choose_edge

    scene = towel()
    scene.keypoints["bottom left"][:2] = [-0.05, -0.15]  # the bottom edge is bunched up
    scene.keypoints["top left"][:2] = [-0.1, 0.15]
    observation = OracleObserver().observe(scene)
    (a, b), _ = choose_edge("towel", observation)
    assert {a, b} == {"bottom right", "top right"}
    (a, b), _ = choose_edge("towel", observation, avoid=(("top right", "bottom right"),))
    assert {a, b} != {"bottom right", "top right"}


def _scored(observation, scores):
    """`observation` as if a detector had scored its keypoints so (unnamed ones: 0.9)."""
    kps = {
        n: kp.model_copy(update={"score": scores.get(n, 0.9)})
        for n, kp in observation.keypoints.keypoints.items()
    }
    keypoints = observation.keypoints.model_copy(update={"keypoints": kps})
    return dataclasses.replace(observation, keypoints=keypoints)


def test_flattening_grasps_the_best_believed_edge():
    from clasp_cli.observation import OracleObserver
    from clasp_cli.planning.embedded.flattening import choose_edge

    truth = OracleObserver().observe(towel())
    (a, b), _ = choose_edge("towel", truth)
    doubted = _scored(truth, {a: 0.1})  # the edge ground truth would take: one end doubted
    (c, d), why = choose_edge("towel", doubted)
    assert a not in (c, d) and "believed" in why
    alike = _scored(truth, {n: 0.2 for n in truth.keypoints.keypoints})  # all doubted alike: as before
    assert set(choose_edge("towel", alike)[0]) == {a, b}


def test_a_detected_edge_much_shorter_or_longer_than_the_flat_garments_is_not_believed():
    from clasp_cli.observation import OracleObserver
    from clasp_cli.planning.embedded.flattening import belief

    truth = OracleObserver().observe(towel())
    points = {n: np.asarray(p, float)[:2] for n, p in truth.points.items()}
    flat = {n: np.array([p[0], -p[1]]) for n, p in points.items()}  # the layout it lies in (y down)
    edge = ("top left", "top right")
    assert belief(_scored(truth, {}), edge, flat) == pytest.approx(0.9)
    for factor in (3.0, 0.6):  # the flat edge three times as long as seen, then 0.6 of it
        wrong = {n: p * factor for n, p in flat.items()}
        assert belief(_scored(truth, {}), edge, wrong) == 0.0
        assert belief(truth, edge, wrong) == 1.0  # ground truth is never misnamed: bunched, not wrong


def test_when_lay_outs_stop_gaining_a_folded_over_corner_is_unfolded():
    scene = towel(lay_out=0.0)  # lay-outs change nothing ...
    scene.keypoints["top left"][:2] = [-0.02, 0.02]  # ... and one corner is folded over to the middle
    result = _run("flatten-towel", scene, max_cycles=6, max_corrections=1, target_coverage=1.5)  # opt in
    kinds = [c["kind"] for c in result.cycles]
    assert kinds[0] == "plan" and "correction" in kinds
    correction = result.cycles[kinds.index("correction")]
    assert correction["steps"] == 'unfold("top left")'
    # back near its corner (the fitted template is the mean towel's, not this square one's)
    assert np.linalg.norm(scene.keypoints["top left"][:2] - [-0.2, 0.2]) < 0.05
    assert correction["measure"]["progress"] > 0.1


def test_an_initial_state_that_failed_to_simulate_is_reported_as_such():
    scene = towel()
    scene.status.ok, scene.status.reason = False, "node 7 went through the table"
    result = _run("flatten-towel", scene)
    assert result.stage == "setup" and not result.success and result.sim_steps == 0
    assert "initial state did not simulate stably: node 7" in result.reason


SNAGGED = DrapeState(stretch=6.8, past_share=0.07, held=2)  # a towel caught on the bar (issue 12's numbers)


def test_a_garment_snagged_on_the_hanger_bar_is_not_let_go():
    scene = towel(drapes=[SNAGGED, SNAGGED])
    result = _run("hang-towel", scene)
    assert result.stage == "execute" and "snagged on the bar" in result.reason
    assert "not let go" in result.reason
    assert [c["kind"] for c in result.cycles] == ["plan", "redrape"]
    assert result.cycles[0]["decision"]["action"] == "retry"
    assert result.cycles[0]["drape"]["stretch"] == 6.8
    assert not [e for e in scene.log if e[0] == "release"]  # the grippers never opened


def test_a_snagged_garment_carried_over_again_is_let_go_once_draped():
    scene = towel(drapes=[SNAGGED])
    result = _run("hang-towel", scene)
    assert [c["kind"] for c in result.cycles] == ["plan", "redrape"]
    assert result.cycles[1]["drape"]["stretch"] < 4.0
    checks_then_releases = [e[0] for e in scene.log if e[0] in ("drape check", "release")]
    assert checks_then_releases == ["drape check", "drape check", "release", "release"]


def test_an_audited_episode_records_how_far_each_seen_keypoint_lay_from_the_truth():
    scene = towel(scale=0.5, lay_out=0.03)
    loaded = _task("flatten-towel", max_cycles=2, min_progress=0.0, target_coverage=1.5)
    spec = EpisodeSpec(task=loaded, instruction=loaded.task.instructions[0], variant=0, resolution=0.04,
                       audit_coverage=True)  # fmt: skip
    record = run_episode(spec, make_scene=scene.built).record()
    first = record["loop"]["initial_audit"]
    assert {"top left", "top right", "bottom left", "bottom right"} <= set(first["error_m"])
    assert all(error < 1e-6 for error in first["error_m"].values())  # oracle keypoints: exactly right
    assert first["seen_xy"]["top left"] == first["true_xy"]["top left"]
    for cycle in record["cycles"]:
        assert "true_coverage" in cycle
        errors = cycle["observed"]["audit"]["error_m"]
        assert errors and max(errors.values()) < 1e-6


def test_the_loop_tells_an_observer_that_listens_where_each_fold_took_hold_and_carried_it(monkeypatch):
    """An observer with `after_cycle` (one that carries a towel's names through folds) hears each played
    cycle's (grasped label, grasped at, carried to) triples: a fold's, or none for a cycle that is no
    fold."""
    import clasp_cli.observation as observation

    heard = []

    class Listening(observation.OracleObserver):
        def after_cycle(self, moves):
            heard.append([(np.round(g[:2], 3), np.round(t[:2], 3)) for _, g, t in moves])

    monkeypatch.setattr(observation, "make_observer", lambda kind, checkpoint=None: Listening())
    scene = towel()
    start = {n: np.round(p[:2], 3) for n, p in scene.keypoints_3d().items()}
    result = _run("fold-towel", scene, FOLD)
    assert len(heard) == len(result.cycles) == 1 and len(heard[0]) == 2
    (left_from, left_to), (right_from, right_to) = heard[0]
    assert np.allclose(left_from, start["top left"], atol=0.02) and np.allclose(
        left_to, start["top right"], atol=0.02
    )
    assert np.allclose(right_from, start["bottom left"], atol=0.02)
    assert np.allclose(right_to, start["bottom right"], atol=0.02)


def test_an_episode_plays_with_the_primitive_library_it_is_given():
    # `clasp run --arms` expands with the robot cell's parameters (a lower lift over the bar), not the
    # simulator's
    from clasp_cli.dsl.primitive_spec import default_primitives

    loaded = _task("hang-towel")
    lower = default_primitives().with_parameters({"moveto": {"max_carry_height": 0.6}})
    highest = {}
    for name, library in (("simulator", None), ("cell", lower)):
        scene = towel()
        spec = EpisodeSpec(task=loaded, instruction=loaded.task.instructions[0], variant=0, resolution=0.04,
                           primitives=library)  # fmt: skip
        result = run_episode(spec, make_scene=scene.built)
        plays = [t for chunk in result.motion for t in chunk.trajectories.values()]
        highest[name] = max(float(t.positions[:, 2].max()) for t in plays)
    assert highest["cell"] == pytest.approx(0.6)
    assert highest["simulator"] > 0.6
