"""Manipulation sequences of T frames made of cheap geometric states (see augment.py).

A sequence is one garment being handled: folded step by step, unfolded, dropped and crumpled,
partially flattened, or dragged by a grasped point; wrinkles drift between frames and the garment's
pose drifts a little, as it does under a robot. Returns vertex positions per frame in the garment's
own frame; the pose and the camera come after.
"""

from __future__ import annotations

import numpy as np

from clasp_cli.perception.dataset import augment

PROGRAMS: tuple[str, ...] = ("fold", "unfold", "crumple", "flatten", "drag")
PROGRAM_WEIGHTS = np.array([0.3, 0.2, 0.15, 0.2, 0.15])


def _progress(frames: int, rng: np.random.Generator) -> np.ndarray:
    """Increasing progress values in [0, 1] for the frames: a random stretch of the motion."""
    start, end = sorted(rng.uniform(0.0, 1.0, size=2))
    start, end = start * 0.5, 0.5 + end * 0.5
    return np.linspace(start, end, frames)


def _folds(flat: np.ndarray, rng: np.random.Generator, progress: np.ndarray) -> list[np.ndarray]:
    count = 1 if rng.random() < 0.6 else 2
    lines = []
    state = flat
    for _ in range(count):  # draw lines on the state each fold starts from, so a 2nd fold crosses the 1st
        point, direction = augment.random_fold_line(state, rng)
        lines.append((point, direction))
        state = augment.fold(state, point, direction, np.pi)
    out = []
    for p in progress:
        state = flat
        for i, (point, direction) in enumerate(lines):
            local = np.clip(p * count - i, 0.0, 1.0)
            if local > 0:
                state = augment.fold(state, point, direction, np.pi * local)
        out.append(state)
    return out


def sample_sequence(flat: np.ndarray, rng: np.random.Generator, frames: int) -> tuple[str, list[np.ndarray]]:
    """(program name, [vertices (N, 3)] * frames)."""
    program = str(rng.choice(PROGRAMS, p=PROGRAM_WEIGHTS))
    progress = _progress(frames, rng)
    field = augment.WrinkleField(rng, amplitude=rng.uniform(0.003, 0.02))
    heap = augment.WrinkleField(rng, amplitude=0.02)
    wrinkle_strength = rng.uniform(0.0, 1.0) * np.ones(frames) + rng.normal(0, 0.1, frames)
    phases = np.cumsum(rng.normal(0.0, 0.4, frames))
    if program in ("fold", "unfold"):
        states = _folds(flat, rng, progress)
        if program == "unfold":
            states = states[::-1]
    elif program in ("crumple", "flatten"):
        amounts = progress * rng.uniform(0.2, 0.6)
        centre = flat[:, :2].mean(0) + rng.normal(0, 0.05, 2)
        states = [augment.crumple(flat, heap, float(a), centre) for a in amounts]
        if program == "flatten":
            states = states[::-1]
    else:  # drag: a grasped point pulled across the table and lifted, the cloth around it following
        anchor = flat[rng.integers(len(flat)), :2]
        move = rng.normal(0.0, 0.12, 2)
        lift = rng.uniform(0.02, 0.12)
        sigma = rng.uniform(0.06, 0.16)
        weight = np.exp(-((flat[:, :2] - anchor) ** 2).sum(1) / (2 * sigma**2))
        base = augment.fold(flat, *augment.random_fold_line(flat, rng), np.pi) if rng.random() < 0.3 else flat
        states = []
        for p in progress:
            s = base.copy()
            s[:, :2] += np.outer(weight, move * p)
            s[:, 2] += weight * lift * np.sin(np.pi * p)
            states.append(s)
    return program, [
        augment.wrinkle(s, field, max(0.0, float(w)), float(ph))
        for s, w, ph in zip(states, wrinkle_strength, phases, strict=True)
    ]
