"""Everyday wording: spelling slips corrected, and every word either read or reported.

The instruction reader (intent.py) works on phrases it knows. Two things stand between it and what
people type:

- spelling: "fold the towle" should be read as "towel" and say so, not refused as naming no garment. A
  word the reader does not know is replaced by the one known word within one edit (two for words of 7
  letters or more; a swap of neighbours is one edit), when exactly one is that close;
- words it does not read: "hold it by the collar", "slowly". Any word that is neither known to a rule
  nor filler (lexicon.FILLER_WORDS) is reported, so the planner refuses (or, lenient, warns) instead of
  planning something that silently ignores a requirement.

The vocabulary is everything the rules read (lexicon.py, the ontology's garments and descriptors) plus
the words of the shipped task files' instructions.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import lru_cache

from clasp_cli.garments.ontology import DESCRIPTOR_ALIASES, DESCRIPTORS, GARMENT_ALIASES
from clasp_cli.planning.reading import lexicon as lx

_WORD = re.compile(r"[a-z]+")
MIN_CORRECTABLE = 4  # shorter words are too close to too many others ("lay"/"lap", "top"/"tip"): only
# a swap of two neighbours corrects them ("teh")


@dataclass
class Reading:
    """The normalised text after corrections, what was corrected, and the words no rule reads."""

    text: str
    corrections: list[tuple[str, str]] = field(default_factory=list)  # (typed, read as)
    unread: list[str] = field(default_factory=list)

    def notes(self) -> list[str]:
        return [f"read {typed!r} as {known!r}" for typed, known in self.corrections]


def _words(phrases) -> set[str]:
    out: set[str] = set()
    for phrase in phrases:
        out.update(_WORD.findall(str(phrase).lower()))
    return out


@lru_cache(maxsize=1)
def vocabulary() -> frozenset[str]:
    """Every word a rule reads, plus filler, plus the words of the shipped tasks' instructions."""
    words: set[str] = set(lx.FILLER_WORDS) | set(lx.STOPWORDS)
    for phrases in lx.FAMILY_VERBS.values():
        words |= _words(phrases)
    for phrases in lx.RECEPTACLE_WORDS.values():
        words |= _words(phrases)
    for parts in lx.PART_SIDES.values():
        words |= _words(parts)
    for parts in lx.GRASP_PARTS.values():
        words |= _words(parts)
    words |= _words(lx.UNSUPPORTED_VERBS) | _words(lx.UNSUPPORTED_GARMENTS) | _words(lx.SIDE_VECTORS)
    words |= _words(lx.PART_NOUNS) | _words(lx.NUMBER_WORDS) | _words(lx.DIVISIONS) | _words(lx.UNITS_M)
    words |= _words(lx.FRACTION_WORDS) | _words(lx.FLATTEN_NOUNS) | _words(lx.FLATTEN_CUES)
    words |= _words(lx.HANDLING_VERBS) | _words(lx.PART_WORDS) | _words(lx.POSITION_WORDS)
    words |= _words(GARMENT_ALIASES) | _words(n for names in DESCRIPTORS.values() for n in names)
    words |= _words(a for aliases in DESCRIPTOR_ALIASES.values() for a in aliases)
    return frozenset(words | _task_words())


def _task_words() -> set[str]:
    from clasp_cli.dsl.task_library import default_tasks

    try:
        library = default_tasks()
    except Exception:  # noqa: BLE001 - a broken task folder is reported by the commands that load it
        return set()
    return _words(p for loaded in library for p in loaded.task.instructions)


def edit_distance(a: str, b: str, limit: int = 2) -> int:
    """Optimal-string-alignment distance (insert, delete, substitute, swap neighbours), capped at limit+1."""
    if abs(len(a) - len(b)) > limit:
        return limit + 1
    previous2: list[int] | None = None
    previous = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        current = [i] + [0] * len(b)
        for j, cb in enumerate(b, 1):
            cost = ca != cb
            current[j] = min(previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost)
            if i > 1 and j > 1 and ca == b[j - 2] and a[i - 2] == cb and previous2 is not None:
                current[j] = min(current[j], previous2[j - 2] + 1)
        if min(current) > limit:
            return limit + 1
        previous2, previous = previous, current
    return previous[-1]


def _swapped(word: str, known: frozenset[str]) -> str | None:
    """A short word with two neighbours swapped ("teh" -> "the"), when exactly one swap is a known word."""
    hits = {word[:i] + word[i + 1] + word[i] + word[i + 2 :] for i in range(len(word) - 1)} & known
    return next(iter(hits)) if len(hits) == 1 else None


def closest_known(word: str, known: frozenset[str] | None = None) -> str | None:
    """The one known word within reach of `word`, or None (none, or two equally close)."""
    known = known or vocabulary()
    if len(word) < MIN_CORRECTABLE:
        return _swapped(word, known)
    limit = 1 if len(word) < 7 else 2
    best: list[tuple[int, str]] = []
    for candidate in known:
        if len(candidate) < MIN_CORRECTABLE or abs(len(candidate) - len(word)) > limit:
            continue
        distance = edit_distance(word, candidate, limit)
        if distance <= limit:
            best.append((distance, candidate))
    if not best:
        return None
    best.sort()
    if len(best) > 1 and best[1][0] == best[0][0]:
        return None  # ambiguous: "fild" is one edit from "fold" and "film"... say nothing rather than guess
    return best[0][1]


def read_words(text: str) -> Reading:
    """Correct spelling slips in normalised text and list the words no rule reads."""
    known = vocabulary()
    corrections: list[tuple[str, str]] = []
    unread: list[str] = []

    def fix(match: re.Match) -> str:
        word = match.group(0)
        if word in known:
            return word
        better = closest_known(word, known)
        if better is None:
            unread.append(word)
            return word
        corrections.append((word, better))
        return better

    fixed = _WORD.sub(fix, text)
    return Reading(fixed, corrections, list(dict.fromkeys(unread)))
