"""Fuzzing every surface that reads untrusted text: no exception escapes, every error names its place.

A short run here (hypothesis draws the damage); `python benchmarks/fuzz.py` is the long run with counts
in docs/reliability.md. The harness itself is clasp_cli/testing/fuzz.py.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from clasp_cli.testing.fuzz import SURFACES, classify, mutate, seeds

FUZZ = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@pytest.mark.parametrize("surface", list(SURFACES))
@FUZZ
@given(seed=st.integers(0, 2**32 - 1), rounds=st.integers(1, 6))
def test_damaged_inputs_are_accepted_or_refused_with_a_place(surface, seed, rounds):
    rng = np.random.default_rng(seed)
    pool = seeds()[surface]
    text = mutate(pool[int(rng.integers(len(pool)))], rng, rounds)
    outcome = classify(SURFACES[surface], text)
    assert not outcome.defect, (outcome, text[:300])
    assert outcome.seconds < 5.0


@pytest.mark.parametrize("surface", list(SURFACES))
@FUZZ
@given(text=st.text(max_size=400))
def test_arbitrary_text_is_accepted_or_refused_with_a_place(surface, text):
    outcome = classify(SURFACES[surface], text)
    assert not outcome.defect, (outcome, text[:300])


def test_every_seed_is_valid_so_damage_is_what_the_harness_measures():
    for surface, pool in seeds().items():
        for text in pool:
            assert classify(SURFACES[surface], text).kind == "ok", (surface, text[:200])
