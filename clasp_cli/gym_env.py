"""CLASP tasks as Gymnasium environments, for comparing learners with CLASP on the same cloth world.

    import gymnasium as gym
    env = gym.make("clasp_cli.gym_env:clasp/fold-towel-v0")   # one env per task file (`clasp tasks list`)
    # or: import clasp_cli.gym_env, then gym.make("clasp/fold-towel-v0")
    obs, info = env.reset(seed=3)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

- observation: ``{"depth": (224, 224) float32 metres, "keypoints": (K, 3) float32 [u, v, visible]}``, the
  keypoints in the garment's descriptor order (`info["descriptors"]`), from the oracle or the detector;
- action: one plan step as ``MultiDiscrete([primitives, places + 1, places + 1])``: a primitive of
  `info["primitives"]` and up to two places (the garment's descriptors, then the scene's receptacles;
  the last index is "none"). `step_text(action)` says it in the plan language. A step the primitives
  cannot take (wrong arity, a receptacle where a keypoint is needed, nothing held to move) is not
  executed: reward `INVALID_REWARD`, `info["invalid"]` says why;
- reward: 1 when the task's success criterion holds (judged whenever both grippers are open, after the
  task's settling time), which also ends the episode; 0 otherwise. A simulation failure ends it too
  (`info["failure"]`); the task's step budget (`max_steps`) truncates it.

The scene, primitives, grounding, motion and criterion are exactly those of `clasp run`: an episode
here is a `clasp run` whose plan comes one step at a time from the agent.
"""

from __future__ import annotations

from typing import Any

import numpy as np

try:  # the optional extra: pip install 'clasp-cloth[gym]'
    import gymnasium as gym
    from gymnasium import spaces
except ImportError as exc:  # pragma: no cover - exercised only without the extra
    raise ImportError(
        "CLASP's gymnasium environments need the extra: pip install 'clasp-cloth[gym]'"
    ) from exc

INVALID_REWARD = -0.01
ENV_PREFIX = "clasp/"
# Primitives an action can name: those whose arguments are places (or none); rotate takes an angle.
PLACE_ARGUMENTS = ("keypoint", "target", "arm")


class ClaspEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(
        self,
        task: str = "fold-towel",
        keypoints: str = "oracle",
        resolution: float | None = None,
        backend: str = "pybullet",
        render_mode: str | None = None,
    ):
        from clasp_cli.dsl.primitive_spec import default_primitives
        from clasp_cli.dsl.task_library import default_tasks
        from clasp_cli.garments.ontology import DESCRIPTORS

        library = default_tasks()
        if task not in library:
            raise ValueError(f"unknown task {task!r}; see `clasp tasks list`")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', not {render_mode!r}")
        self.loaded = library[task]
        self.task = self.loaded.task
        self.keypoint_source = keypoints
        self.resolution = resolution  # cloth node spacing, metres (None: the garments' default)
        self.backend = backend
        self.render_mode = render_mode
        self.primitives = default_primitives()
        self.primitive_names = tuple(
            n for n in self.primitives.names() if self.primitives[n].arguments.type in PLACE_ARGUMENTS
        )
        self.descriptors = tuple(DESCRIPTORS[self.task.garment])
        self.places = self.descriptors + tuple(self.task.scene.receptacles())
        none = len(self.places)
        self.action_space = spaces.MultiDiscrete([len(self.primitive_names), none + 1, none + 1])
        self.observation_space = spaces.Dict(
            {
                "depth": spaces.Box(0.0, 5.0, (224, 224), np.float32),
                "keypoints": spaces.Box(-1e4, 1e4, (len(self.descriptors), 3), np.float32),
            }
        )
        self._scene = None
        self._observation = None
        self._names_at_start: dict[str, str] = {}
        self._steps = 0

    # --- the plan step an action names -------------------------------------------------------------
    def step_of(self, action) -> Any:
        """The plan Step for an action, or a ValueError saying why it names none."""
        from clasp_cli.dsl.models import KeypointArg, ReceptacleArg, Step

        primitive = self.primitive_names[int(action[0])]
        spec = self.primitives[primitive]
        chosen = [self.places[int(i)] for i in action[1:] if int(i) < len(self.places)]
        kind = spec.arguments.type
        if kind == "arm":
            chosen = []  # release() lets go of everything: the places are not used
        if not spec.arguments.min <= len(chosen) <= spec.arguments.max:
            raise ValueError(
                f"{primitive} takes {spec.arguments.min} to {spec.arguments.max} places, not {len(chosen)}"
            )
        args = []
        for place in chosen:
            if place in self.descriptors:
                args.append(KeypointArg(name=place))
            elif kind == "target":
                args.append(ReceptacleArg(name=place))
            else:
                raise ValueError(f"{primitive} needs keypoints, not the {place}")
        return Step(primitive=primitive, args=args)

    def step_text(self, action) -> str:
        from clasp_cli.dsl.plan_text import step_text

        try:
            return step_text(self.step_of(action))
        except ValueError as exc:
            return f"(no step: {exc})"

    # --- gymnasium ---------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        from clasp_cli.episode import choose_variant
        from clasp_cli.garments import make_garment
        from clasp_cli.loop.flat_estimate import FlatEstimate
        from clasp_cli.observation import make_observer
        from clasp_cli.primitives import HOME, ArmState
        from clasp_cli.sim import ClothScene

        self.close()
        episode_seed = int(self.np_random.integers(0, 2**31 - 1)) if seed is None else int(seed)
        variant = (options or {}).get("variant")
        if variant is None:
            variant = choose_variant(self.task.garment, self.task.split, episode_seed)
        spacing = self.resolution
        if spacing is None:
            from clasp_cli.sim.backends import garment_spacing

            spacing = garment_spacing(self.backend, self.task.family)
        self._mesh = (
            make_garment(self.task.garment, variant)
            if spacing is None
            else make_garment(self.task.garment, variant, spacing)
        )
        self._scene = ClothScene(
            self.task.scene,
            self._mesh,
            self.task.initial_state,
            seed=episode_seed,
            backend=self.backend,
            family=self.task.family,
        )
        self._scene.set_gripper_positions(dict(HOME))
        self._observer = make_observer(self.keypoint_source)
        self._estimate = FlatEstimate(self.task.garment)
        self._state = ArmState(
            positions={a: np.array(p, dtype=float) for a, p in self._scene.gripper_positions().items()}
        )
        from clasp_cli.execution import Executor
        from clasp_cli.sim.backends import settles_until_calm

        self._executor = Executor(self._scene, settle_until_calm=settles_until_calm(self.backend))
        self._steps = 0
        self._observe()
        self._names_at_start = self._scene.keypoint_names()  # what the criterion's names mean (episode.py)
        return self._obs(), self._info(variant=variant, seed=episode_seed)

    def step(self, action):
        from clasp_cli.execution import ExecutionFailed
        from clasp_cli.primitives import ExpandContext, Grounding, PrimitiveError, expand_step

        if self._scene is None:
            raise RuntimeError("call reset() before step()")
        self._steps += 1
        truncated = self._steps >= self.task.max_steps
        try:
            step = self.step_of(action)
        except ValueError as exc:
            return self._obs(), INVALID_REWARD, False, truncated, self._info(invalid=str(exc))
        grounding = Grounding(
            self._observation.points,
            self.task.scene,
            flat=self._estimate.layout(),
            surface=self._observation.mask_points(),
        )
        try:
            spec = self.primitives[step.primitive]
            phases = expand_step(step, ExpandContext(spec, grounding, self._state, self.task.family))
        except PrimitiveError as exc:
            return self._obs(), INVALID_REWARD, False, truncated, self._info(invalid=str(exc))
        try:
            self._executor.play(phases)
        except ExecutionFailed as exc:
            self._observe()
            return self._obs(), 0.0, True, truncated, self._info(failure=str(exc))
        success, reason = False, None
        if not self._state.held:  # both grippers open: judge the task as it stands
            success, reason = self._judge()
        self._observe()
        info = self._info(step=self.step_text(action), judged=reason)
        return self._obs(), 1.0 if success else 0.0, success, truncated and not success, info

    def render(self):
        if self.render_mode != "rgb_array" or self._observation is None:
            return None
        from clasp_cli.pictures import depth_picture

        return depth_picture(self._observation.depth, self._observation.keypoints, upscale=1)

    def close(self):
        if self._scene is not None:
            self._scene.close()
            self._scene = None

    # --- helpers -----------------------------------------------------------------------------------
    def _observe(self) -> None:
        self._observation = self._observer.observe(self._scene)
        self._estimate.update(self._observation)

    def _judge(self) -> tuple[bool, str]:
        from clasp_cli import evaluation
        from clasp_cli.execution import settle_for_judging

        calm = self._executor.settle_until_calm
        settle_for_judging(self._scene, evaluation.settle_time(self.task), until_calm=calm)
        if not self._scene.status.ok:
            return False, f"simulation failed while settling: {self._scene.status.reason}"
        flat = self._mesh.vertices.copy()
        flat[:, 2] = self._scene.rest_height
        names = self._names_at_start
        flat_kps = {names.get(k, k): flat[i] for k, i in self._mesh.keypoint_vertices.items()}
        nodes = self._scene.node_positions()
        outcome = evaluation.evaluate(self.task, nodes, flat, flat_kps, box_floor_z=self._scene.box_floor_z)
        return bool(outcome.success), outcome.reason

    def _obs(self) -> dict[str, np.ndarray]:
        depth = np.nan_to_num(np.asarray(self._observation.depth, np.float32), nan=0.0, posinf=5.0)
        depth = np.clip(depth, 0.0, 5.0).astype(np.float32)
        kps = self._observation.keypoints
        rows = []
        for name in self.descriptors:  # a keypoint the detector did not report: zeros, not visible
            kp = kps.keypoints.get(name)
            rows.append((kp.u, kp.v, float(kp.visible)) if kp is not None else (0.0, 0.0, 0.0))
        keypoints = np.clip(np.array(rows, np.float32), -1e4, 1e4).astype(np.float32)
        return {"depth": depth, "keypoints": keypoints}

    def _info(self, **extra) -> dict[str, Any]:
        return {
            "task": self.task.id,
            "descriptors": self.descriptors,
            "places": self.places,
            "primitives": self.primitive_names,
            "held": sorted(self._state.held) if getattr(self, "_state", None) else [],
            "steps": self._steps,
            **{k: v for k, v in extra.items() if v is not None},
        }


def register_envs() -> list[str]:
    """Register `clasp/<task id>-v0` for every task in the library (gymnasium's plugin entry point)."""
    from gymnasium.envs.registration import register, registry

    from clasp_cli.dsl.task_library import default_tasks

    ids = []
    for task_id in default_tasks().ids():
        env_id = f"{ENV_PREFIX}{task_id}-v0"
        if env_id not in registry:
            register(id=env_id, entry_point="clasp_cli.gym_env:ClaspEnv", kwargs={"task": task_id})
        ids.append(env_id)
    return ids


ENV_IDS = register_envs()  # importing this module registers every task (gym.make("clasp_cli.gym_env:..."))
