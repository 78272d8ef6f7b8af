"""CLASP tasks as Gymnasium environments: registered per task, gymnasium's own checker passes (for the fold
env; for one env of every family with `pytest -m slow`), a scripted plan earns the reward, a step the
primitives cannot take is refused, not run."""

from __future__ import annotations

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")  # the [gym] extra (also in [test])

from gymnasium.utils.env_checker import check_env  # noqa: E402

from clasp_cli.dsl.task_library import default_tasks  # noqa: E402

COARSE = 0.04  # m between cloth nodes: seconds an episode


def make(task: str, **kwargs):
    return gym.make(f"clasp_cli.gym_env:clasp/{task}-v0", resolution=COARSE, **kwargs)


def action(env, primitive: str, *places: str) -> np.ndarray:
    base = env.unwrapped
    none = len(base.places)
    idx = [base.places.index(p) for p in places] + [none] * (2 - len(places))
    return np.array([base.primitive_names.index(primitive), *idx])


def test_every_task_is_an_environment():
    from clasp_cli.gym_env import ENV_IDS

    assert ENV_IDS == [f"clasp/{t}-v0" for t in default_tasks().ids()]


# The env is one class for every family; the fold env's check (3 s) is the default run's, the other
# families' (4-5 s each: a hanger, a box, a crumpled reset) are slow.
FAMILY_ENVS = ["fold-towel"] + [
    pytest.param(t, marks=pytest.mark.slow) for t in ("flatten-towel", "hang-towel", "place-towel")
]


@pytest.mark.parametrize("task", FAMILY_ENVS)
def test_gymnasiums_checker_passes_for_each_family(task):
    env = make(task, render_mode="rgb_array")
    try:
        check_env(env.unwrapped, skip_render_check=False)
    finally:
        env.close()


def test_a_plan_played_step_by_step_earns_the_reward():
    env = make("fold-towel")
    obs, info = env.reset(seed=1)
    assert obs["depth"].shape == (224, 224) and obs["keypoints"].shape == (len(info["descriptors"]), 3)
    steps = [("grasp", "top left", "bottom left"), ("moveto", "top right", "bottom right"), ("release",)]
    rewards = []
    for step in steps:
        obs, reward, terminated, truncated, info = env.step(action(env, *step))
        rewards.append(reward)
    env.close()
    assert rewards == [0.0, 0.0, 1.0] and terminated and not truncated
    assert "folded" in info["judged"]


def test_a_step_the_primitives_cannot_take_is_not_run():
    env = make("hang-towel")
    env.reset(seed=2)
    base = env.unwrapped
    _, reward, terminated, _, info = env.step(action(env, "moveto", "hanger"))  # nothing held
    assert reward < 0 and not terminated and "nothing is held" in info["invalid"]
    _, reward, _, _, info = env.step(action(env, "grasp", "hanger"))  # a receptacle is not a keypoint
    assert reward < 0 and "keypoints" in info["invalid"]
    assert base.step_text(action(env, "grasp", "top left", "top right")) == 'grasp("top left", "top right")'
    env.close()
