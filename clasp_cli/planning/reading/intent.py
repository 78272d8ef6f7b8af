"""Reading an instruction into an intent, by rules: garment, task family, and fold requirements.

Rules, not sentence embeddings, decide everything that changes the plan's geometry: an embedding cannot
tell "left to right" from "right to left" (their cosine similarity is 1.00). The reading is deterministic
and explainable; what it cannot read is reported as a problem, so the planner refuses instead of guessing.

An instruction is split into clauses ("fold the towel in half, then in half again"); each clause has a
family (fold / flatten / hang / place) and, for folds, a FoldSpec: the motion of the moving side in the
garment's frame, where its edge lands, and how many times.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from typing import Literal

from clasp_cli.garments.ontology import CATEGORIES, DESCRIPTOR_ALIASES, DESCRIPTORS, GARMENT_ALIASES
from clasp_cli.planning.reading import lexicon as lx

Motion = tuple[int, int]  # (x, y) in the garment frame: x toward its right, y toward its bottom


_DIAGONAL = r"diagonal|diagonally|corner to corner|triangle|crosswise diagonal"


@dataclass(frozen=True)
class Target:
    """Where the moving edge lands.

    relative: a fraction of the current (possibly folded) extent from the moving edge (1 = the opposite
    edge: a half fold); absolute: a fraction of the flat garment's extent ("a third", "to the center");
    margin_m: that far short of the far edge ("leave 5 cm"); depth_m: the fold line that far in.
    """

    kind: Literal["relative", "absolute", "margin", "depth"] = "relative"
    value: float = 1.0

    def signature(self) -> tuple:
        return (self.kind, round(self.value, 3))


@dataclass(frozen=True)
class FoldSpec:
    kind: Literal["fold", "corner", "sleeves"] = "fold"
    motion: Motion | None = None  # None: the retrieved example's (or the alternation's) direction
    axis: Literal["length", "width"] | None = None  # "lengthwise": resolved on the garment's shape
    target: Target = field(default_factory=Target)
    times: int = 1
    pattern: Literal["halves", "thirds", "gate"] | None = None  # "in quarters" / "in thirds" / "sides in"
    again: bool = False  # "... in half again": the next fold of an alternation
    counted: bool = False  # times from "twice" / "N times" (same direction when one is given)
    points: tuple[str, str] | None = None  # corner fold: descriptor onto descriptor
    sides: tuple[str, ...] = ()  # sleeves folded in: ("left", "right")

    def signature(self) -> tuple:
        """What a task's requirement is made of (used to match instructions to task files)."""
        return (
            self.kind, self.motion, self.axis, self.target.signature(), self.times, self.pattern,
            self.again, self.counted, self.points, self.sides,
        )  # fmt: skip


@dataclass(frozen=True)
class Clause:
    text: str
    family: str | None
    verb: str | None = None
    receptacle: str | None = None
    fold: FoldSpec | None = None
    hold: tuple[str, ...] = ()  # "by the shoulders": the keypoints to hold the garment by

    def signature(self) -> tuple:
        return (
            (self.family, self.receptacle if self.family in ("hang", "place") else None)
            + (self.fold.signature() if self.fold else ())
            + ((("hold",) + self.hold) if self.hold else ())
        )


@dataclass
class Intent:
    instruction: str
    text: str  # normalised
    garment: str | None
    clauses: list[Clause]
    problems: list[str] = field(default_factory=list)  # why it cannot be planned, if it cannot
    corrections: list[tuple[str, str]] = field(default_factory=list)  # spelling: (typed, read as)
    unread: list[str] = field(default_factory=list)  # words no rule reads (the planner reports them)

    @property
    def family(self) -> str | None:
        """The task family: that of the last clause that has one (a fold then a placing is a placing)."""
        families = [c.family for c in self.clauses if c.family]
        return families[-1] if families else None

    def signature(self) -> tuple:
        return (self.garment, tuple(c.signature() for c in self.clauses))

    def to_dict(self) -> dict:
        def fold(spec: FoldSpec | None) -> dict | None:
            if spec is None:
                return None
            return {
                "kind": spec.kind,
                "motion": list(spec.motion) if spec.motion else None,
                "axis": spec.axis,
                "target": {"kind": spec.target.kind, "value": round(spec.target.value, 4)},
                "times": spec.times,
                "pattern": spec.pattern,
                "again": spec.again,
                "points": list(spec.points) if spec.points else None,
                "sides": list(spec.sides),
            }

        return {
            "garment": self.garment,
            "family": self.family,
            "clauses": [
                {"text": c.text, "family": c.family, "verb": c.verb, "receptacle": c.receptacle,
                 "fold": fold(c.fold), "hold": list(c.hold)}
                for c in self.clauses
            ],
            "problems": list(self.problems),
            "corrections": [list(c) for c in self.corrections],
            "unread": list(self.unread),
        }  # fmt: skip


# --- normalisation -----------------------------------------------------------------------------------
def normalise(text: str) -> str:
    """Lower case; hyphens as spaces; punctuation out except what numbers need (2.5, 1/3, 50%)."""
    text = text.lower().replace("centre", "center").replace("’", "'")
    text = re.sub(r"(?<=\d)\s*-\s*(?=\d)", " to ", text)
    text = re.sub(r"[-_]", " ", text)
    text = re.sub(r"(?<!\d)\.|\.(?!\d)", " ", text)
    text = re.sub(r"[^a-z0-9./%;,' ]", " ", text)
    text = text.replace("'s", "").replace("'", "")
    return re.sub(r"\s+", " ", text).strip()


def _alternation(phrases) -> str:
    return "|".join(re.escape(p) for p in sorted(set(phrases), key=len, reverse=True))


def _find(pattern: str, text: str) -> re.Match | None:
    return re.search(rf"(?<![a-z0-9]){pattern}(?![a-z0-9])", text)


# --- garment ---------------------------------------------------------------------------------------
_GARMENT_WORDS = {k: v for k, v in GARMENT_ALIASES.items()}
_GARMENT_RE = re.compile(rf"(?<![a-z0-9])(?:{_alternation(_GARMENT_WORDS)})(?![a-z0-9])")
_UNSUPPORTED_GARMENT_RE = re.compile(rf"(?<![a-z0-9])(?:{_alternation(lx.UNSUPPORTED_GARMENTS)})(?![a-z0-9])")
# Parts that only one garment has, for "fold the sleeves in" with no garment named.
_PART_GARMENT = lx.PART_GARMENT


def strip_garment(text: str) -> str:
    """The clause without its garment words ("the left edge of the towel" -> "the left edge")."""
    text = re.sub(
        rf"(?<![a-z0-9])(?:of |on |for )?(?:the |this |that |your |my |a )?(?:{_GARMENT_RE.pattern})",
        " ",
        text,
    )
    return re.sub(r"\s+", " ", text).strip()


def _garments(text: str) -> list[str]:
    found = [_GARMENT_WORDS[m.group(0)] for m in _GARMENT_RE.finditer(text)]
    return list(dict.fromkeys(found))


# --- clauses ---------------------------------------------------------------------------------------
_ALL_VERBS = {phrase: fam for fam, phrases in lx.FAMILY_VERBS.items() for phrase in phrases}
_VERB_RE = re.compile(
    rf"(?<![a-z0-9])(?:{_alternation(list(_ALL_VERBS) + list(lx.UNSUPPORTED_VERBS))})(?![a-z0-9])"
)
# Verbs whose family depends on where the garment goes: the receptacle decides, else this default.
_WEAK_VERBS: dict[str, str | None] = {
    "put": None, "move": None, "carry": None, "bring": None, "place": "place", "drop": "place",
    "transfer": "place", "throw": "place", "toss": "place", "deposit": "place", "lay": "flatten",
}  # fmt: skip
# Explicit sequencing always starts a new clause; "and" or a comma only when a verb follows.
_SPLIT_RE = re.compile(
    r"\s*(?:;|,?\s*\band then\b|,?\s*\bthen\b|,?\s*\bafter that\b|,?\s*\bafterwards\b"
    r"|,?\s*\bfollowed by\b)\s*"
)


def _split_clauses(text: str) -> list[str]:
    parts = [p.strip(" ,") for p in _SPLIT_RE.split(text) if p and p.strip(" ,")]
    out: list[str] = []
    verbs = _alternation(_ALL_VERBS)
    for part in parts:
        pieces = re.split(rf"\s*(?:,\s*and|,|\band)\s+(?=(?:{verbs})(?![a-z0-9]))", part)
        out += [p.strip(" ,") for p in pieces if p.strip(" ,")]
    return out or [text]


def _verb(clause: str) -> tuple[str | None, str | None, bool]:
    """(verb phrase, its family, unsupported?) for the first verb in the clause."""
    for match in _VERB_RE.finditer(clause):
        phrase = match.group(0)
        if phrase in lx.UNSUPPORTED_VERBS:
            return phrase, None, True
        return phrase, _ALL_VERBS[phrase], False
    return None, None, False


_RECEPTACLE_RE = {
    name: re.compile(rf"(?<![a-z0-9])(?:{_alternation(words)})(?![a-z0-9])")
    for name, words in lx.RECEPTACLE_WORDS.items()
}


def _receptacle(clause: str) -> str | None:
    hits = [(m.start(), name) for name, rx in _RECEPTACLE_RE.items() if (m := rx.search(clause))]
    return min(hits)[1] if hits else None


# --- fold requirements -----------------------------------------------------------------------------
_SIDE = _alternation(lx.SIDE_VECTORS)
_NOUN = _alternation(lx.PART_NOUNS)
# "onto", "over to", and the same after an adverb ("up over the upper half", "back to the left").
_TO = (
    r"(?:(?:up|down|back|across|over|all the way) )?"
    r"(?:over to|across to|on top of|to meet|up to|down to|onto|on to|in to|over|towards|toward|to|into"
    r"|across)"
)
_ADVERBS = "upwards|upward|up|downwards|downward|down|over|across|in"
_CENTER = (
    r"(?:to|onto|towards|toward|at|over|into) the (?:center|middle)(?: line| of the \w+)?"
    r"|centerline|center line|midline|middle line|meet in the middle"
)
_LEAVE = r"leav(?:e|ing)|keep(?:ing)?|with|showing|exposing"
_MARGIN_WORDS = (
    "short of|from|before|away from|shy of|gap|margin|border|strip|band|uncovered|showing|exposed|visible"
)
_NUM = r"(?P<n>\d+(?:\.\d+)?|" + _alternation(lx.NUMBER_WORDS) + r")"
_UNIT = r"(?P<u>" + _alternation(lx.UNITS_M) + r")"


def _side_alternation(garment: str | None) -> str:
    parts = list(lx.PART_SIDES.get(garment or "", {}))
    return _alternation(list(lx.SIDE_VECTORS) + parts)


def _side_vector(word: str, garment: str | None) -> Motion:
    word = lx.PART_SIDES.get(garment or "", {}).get(word, word)
    return lx.SIDE_VECTORS.get(word) or {"up": (0, -1), "down": (0, 1)}[word]


def _sign(value: int) -> int:
    return (value > 0) - (value < 0)


def _motion(source: str | None, dest: str | None, garment: str | None) -> Motion | None:
    if source and dest:
        a, b = _side_vector(source, garment), _side_vector(dest, garment)
        # A corner onto the corner at the same height ("top left to top right") moves along x only.
        return (_sign(b[0] - a[0]), _sign(b[1] - a[1]))
    if source:
        a = _side_vector(source, garment)
        return (-a[0], -a[1])
    if dest:
        return _side_vector(dest, garment)
    return None


def _descriptor_alternation(garment: str | None) -> str | None:
    if garment is None:
        return None
    names = list(DESCRIPTORS[garment]) + list(DESCRIPTOR_ALIASES.get(garment, {}))
    return _alternation(names)


def _canonical(garment: str, name: str) -> str:
    return name if name in DESCRIPTORS[garment] else DESCRIPTOR_ALIASES[garment][name]


def _number(text: str) -> float:
    return float(lx.NUMBER_WORDS.get(text, text)) if text in lx.NUMBER_WORDS else float(text)


def fold_spec(clause: str, garment: str | None, problems: list[str]) -> FoldSpec:
    """The fold requirements of one clause (garment words already stripped); problems are appended."""
    spec = FoldSpec()
    text = clause

    # Corner folds: a keypoint onto another ("the top left corner to the center"). Said with "diagonally"
    # it is a fold along the diagonal instead ("diagonally from the top left corner to the bottom right
    # corner"): on a towel that is not square the corner does not land on the opposite one.
    desc = _descriptor_alternation(garment)
    if desc and not _find(_DIAGONAL, text):
        m = _find(
            rf"(?P<a>{desc})(?: corner| point| tip)? {_TO} (?:the )?(?P<b>{desc})(?: corner| point)?", text
        )
        if m:
            a, b = _canonical(garment, m.group("a")), _canonical(garment, m.group("b"))
            if a != b:
                return FoldSpec(kind="corner", points=(a, b))

    # Sleeves folded in (T-shirt): one-arm folds of each sleeve over the body.
    sleeves = _find(r"(?:(?P<which>left|right|both) )?sleeves?", text)
    if sleeves and garment not in (None, "tshirt"):
        problems.append(f"a {garment} has no sleeves")
    elif sleeves:
        which = sleeves.group("which")
        return FoldSpec(kind="sleeves", sides=("left", "right") if which in (None, "both") else (which,))

    side = _side_alternation(garment)
    source = dest = None
    patterns = (
        rf"from (?:the )?(?P<a>{side})(?: (?:{_NOUN}))? {_TO} (?:the )?(?P<b>{side})(?![a-z])",
        rf"(?P<a>{side})(?: (?:{_NOUN}))? {_TO} (?:the )?(?P<b>{side})(?![a-z])",
        rf"from (?:the )?(?P<a>{side})(?![a-z])",
        rf"(?:towards|toward|to|onto|over to) (?:the )?(?P<b>{side})(?: (?:{_NOUN}))?(?![a-z])",
        rf"(?P<a>{side}) (?:{_NOUN})(?![a-z])",
        rf"(?P<a>{side})(?: (?:{_NOUN}))? (?:{_ADVERBS})(?![a-z])",
        # "Fold it down" is a direction; "fold up" is the phrasal verb, so only "upward(s)" counts.
        r"(?P<b>up)wards?(?![a-z])|(?P<c>down)(?:wards?)?(?![a-z])",
    )
    for pattern in patterns:
        m = _find(pattern, text)
        if m:
            groups = m.groupdict()
            source, dest = groups.get("a"), groups.get("b") or groups.get("c")
            break
    motion = _motion(source, dest, garment)
    if motion == (0, 0):
        problems.append(f"cannot fold from the {source} to the {dest}: they are the same side")
        motion = None

    diagonal = _find(_DIAGONAL, text)
    if diagonal:
        if motion is None:
            motion = (1, 1)
        elif 0 in motion:
            motion = (motion[0] or 1, motion[1] or 1)
    if _find(r"lengthwise|lengthways|long way|along its length|along the length", text):
        spec = replace(spec, axis="length")
    elif _find(r"widthwise|widthways|crosswise|short way|along its width|across its width", text):
        spec = replace(spec, axis="width")
    spec = replace(spec, motion=motion)

    # Times: "in quarters", "in thirds", "twice", "three times", "again".
    division = _find(
        r"(?:in|into) (?:two|half|halves)"
        r"|(?<!one )(?<!three )(?<![0-9] )(?P<d>halves|quarters|fourths|eighths|thirds)"
        r"|(?:in|into) (?P<e>three|four)(?! times)",
        text,
    )
    if division and (division.group("d") or division.group("e")):
        pattern, folds = lx.DIVISIONS[division.group("d") or division.group("e")]
        if folds > 1 or pattern == "thirds":
            # Quarters: a strip, halved the same way twice; eighths alternate as "three times" does.
            spec = replace(spec, pattern=pattern, times=folds, counted=folds > 2)
    elif _find(r"trifold|tri fold|letter fold", text):
        spec = replace(spec, pattern="thirds", times=2)
    count = _find(rf"(?P<c>once|twice|thrice|(?:{_alternation(lx.NUMBER_WORDS)}|\d+) times)", text)
    if count:
        word = count.group("c").split()[0]
        n = lx.NUMBER_WORDS.get(word)
        times = int(n) if n is not None else int(word)
        if spec.pattern == "halves":
            times = spec.times * times if spec.times > 1 else times
        if not 1 <= times <= 4:
            problems.append(f"{times} folds is more than this planner can stack (at most 4)")
            times = max(1, min(times, 4))
        spec = replace(
            spec, times=times, pattern=spec.pattern or ("halves" if times > 1 else None), counted=times > 1
        )
    if _find(r"again", text):
        spec = replace(spec, again=True)

    # Both sides in: a letter fold ("by a third", the default) or a gate fold ("to the middle").
    both = _find(r"both sides|both edges|the sides|each side|two sides|sides in", text)
    if both and spec.motion is None and spec.pattern is None:
        inner: list[str] = []
        target = _target(text, inner)
        gate = target is not None and target.kind == "absolute" and abs(target.value - 0.5) < 1e-9
        return replace(spec, pattern="gate" if gate else "thirds", times=2)

    # Position: where the moving edge lands.
    target = _target(text, problems)
    if target is not None:
        if spec.times > 1:
            problems.append(
                "a fold position together with several folds is ambiguous: give one fold per clause"
            )
        spec = replace(spec, target=target)
    return spec


def _target(text: str, problems: list[str]) -> Target | None:
    m = _find(
        rf"(?P<f>{_alternation(lx.FRACTION_WORDS)}|\d+(?:\.\d+)? ?%|\d+(?:\.\d+)? percent) of the way", text
    )
    if m:
        return _reach_target(_fraction(m.group("f")), problems)
    m = _find(r"halfway (?:across|over)|half way (?:across|over)", text)
    if m:
        return Target("absolute", 0.5)
    m = _find(rf"(?:{_LEAVE}) (?:a |an |about |roughly )?{_NUM} ?{_UNIT}", text) or _find(
        rf"{_NUM} ?{_UNIT} (?:{_MARGIN_WORDS})", text
    )
    if m:
        return Target("margin", _number(m.group("n")) * lx.UNITS_M[m.group("u")])
    m = _find(rf"{_NUM} ?{_UNIT}", text)
    if m:
        return Target("depth", _number(m.group("n")) * lx.UNITS_M[m.group("u")])
    m = _find(_CENTER, text)
    if m:
        return Target("absolute", 0.5)
    m = _find(rf"(?P<f>{_alternation(k for k in lx.FRACTION_WORDS)})", text)
    if m:
        fraction = lx.FRACTION_WORDS[m.group("f")]
        # "Fold a third over": the fold line a third in, so the edge lands at two thirds.
        if 2 * fraction > 1.0 + 1e-9:
            problems.append(
                f"folding {m.group('f')} over would carry the edge past the opposite edge; "
                "a fold covers at most half"
            )
            return None
        return Target("absolute", 2 * fraction)
    return None


def _fraction(text: str) -> float:
    text = text.strip()
    if text in lx.FRACTION_WORDS:
        return lx.FRACTION_WORDS[text]
    return float(re.sub(r"[^0-9.]", "", text)) / 100.0


def _reach_target(fraction: float, problems: list[str]) -> Target | None:
    if not 0.0 < fraction <= 1.0:
        problems.append(f"a fold can carry the edge 0 to 100% of the way, not {fraction:.0%}")
        return None
    return Target("absolute", fraction)


# --- the whole instruction --------------------------------------------------------------------------
def parse_instruction(instruction: str, garment: str | None = None) -> Intent:
    """Read an instruction. `garment` (canonical) is used when the text names none ("fold it").

    Spelling slips are corrected first (wording.py: "towle" -> "towel", in `corrections`); the words no
    rule reads are listed in `unread` for the planner to refuse or warn about.
    """
    from clasp_cli.planning.reading.wording import read_words

    reading = read_words(normalise(instruction))
    text = reading.text
    problems: list[str] = []
    named = _garments(text)
    if len(named) > 1:
        problems.append(f"the instruction names several garments ({', '.join(named)}); plan one at a time")
    resolved = named[0] if named else garment
    if named and garment and named[0] != garment:
        problems.append(f"the instruction speaks of a {named[0]} but the garment given is a {garment}")
    other = _UNSUPPORTED_GARMENT_RE.search(text)
    if other and not named:
        problems.append(f"{other.group(0)!r} is not a garment CLASP knows ({', '.join(CATEGORIES)})")
    elif resolved is None:
        for word, implied in _PART_GARMENT.items():
            if _find(word, text):
                resolved = implied
                break
    if resolved is not None:
        problems += _missing_parts(text, resolved)
    clauses: list[Clause] = []
    previous: str | None = None
    hold: tuple[str, ...] = ()  # from a handling clause ("hold the shirt by the collar and ...")
    for piece in _split_clauses(text):
        held = _hold(piece, resolved, problems)
        if _find(_FLATTEN_CUE, piece):  # "get the wrinkles out": flattening, whatever the verb
            clauses.append(Clause(piece, "flatten", "get the wrinkles out", None, None, held or hold))
            previous, hold = "flatten", ()
            continue
        verb, family, unsupported = _verb(piece)
        if verb is None and _find(_HANDLING_ONLY, piece):
            hold = held or hold  # "take the towel": not a task; "hold it by the collar": where to hold
            continue
        if unsupported:
            from clasp_cli.dsl.primitive_spec import default_primitives  # the registry, not a copy

            names = ", ".join(default_primitives().names())
            problems.append(
                f"cannot {verb}: the planner folds, flattens, hangs and places garments (primitives: {names})"
            )
            continue
        core = strip_garment(piece)
        receptacle = _receptacle(piece)
        if receptacle and (family is None or verb in _WEAK_VERBS or family in ("hang", "place")):
            family = lx.RECEPTACLE_FAMILY[receptacle]
        elif verb in _WEAK_VERBS:
            if _find(rf"(?:{_side_alternation(resolved)})(?: (?:{_NOUN}))? {_TO}", core):
                family = "fold"  # "move the left edge onto the right edge"
            elif verb == "put" and _find("away", piece):
                family = "place"
            else:
                family = _WEAK_VERBS[verb]
        if family is None and previous is not None and verb is None:
            family = previous  # "..., then in half again"
        if (
            family is None
            and verb is None
            and _find(r"in half|in thirds|in quarters|diagonally|lengthwise", piece)
        ):
            family = "fold"
        if family == "place" and receptacle is None:
            receptacle = "box"  # "put away", "store": into the scene's box
        if family == "hang" and receptacle is None:
            receptacle = "hanger"
        fold = fold_spec(core, resolved, problems) if family == "fold" else None
        clauses.append(Clause(piece, family, verb, receptacle, fold, held or hold))
        previous, hold = family or previous, ()
    if hold:  # "hold the towel by its corners" and nothing else: no task to hold it for
        problems.append("the instruction says how to hold the garment but not what to do with it")
    return Intent(instruction, text, resolved, clauses, problems, reading.corrections, reading.unread)


# --- everyday wording: flattening without a verb, handling clauses, held parts ----------------------
_FLATTEN_NOUN = _alternation(lx.FLATTEN_NOUNS)
_FLATTEN_CUE = (
    rf"(?:{_alternation(lx.FLATTEN_CUES)}) (?:\w+ ){{0,4}}?(?:{_FLATTEN_NOUN})"
    rf"|(?:{_FLATTEN_NOUN}) (?:\w+ ){{0,3}}?out|(?:no|without) (?:\w+ )?(?:{_FLATTEN_NOUN})"
)
_HANDLING_ONLY = rf"^(?:(?:{_alternation(lx.FILLER_WORDS)}) )*(?:{_alternation(lx.HANDLING_VERBS)})(?![a-z])"


def _hold(piece: str, garment: str | None, problems: list[str]) -> tuple[str, ...]:
    """Keypoints named by "by the <part>" ("hang it by the shoulders"), checked against the garment."""
    if garment is None:
        return ()
    parts = lx.GRASP_PARTS.get(garment, {})
    names = _alternation([*parts, *lx.PART_WORDS, "corners", "corner", "edges", "edge", "ends"])
    m = _find(rf"by (?:the |its |their |both |two |each )*(?P<part>{names})", piece)
    if m is None:
        return ()
    part = m.group("part")
    if part in parts:
        return parts[part]
    held_by = ", ".join(f"the {p}" for p in parts)
    problems.append(f"cannot hold the {garment} by the {part}: it can be held by {held_by}")
    return ()


def _missing_parts(text: str, garment: str) -> list[str]:
    """A part named for a garment that has none ("fold the towel's hem up"): refused, not ignored."""
    has = set()
    for phrase in [*lx.PART_SIDES.get(garment, {}), *lx.GRASP_PARTS.get(garment, {}), *DESCRIPTORS[garment],
                   *DESCRIPTOR_ALIASES.get(garment, {})]:  # fmt: skip
        has.update(phrase.split())
    if garment == "tshirt":
        has.update({"sleeve", "sleeves", "arms", "arm"})
    for word in lx.PART_WORDS:
        if word not in has and _find(word, text):
            return [
                f"a {garment} has no {word} CLASP can see (its keypoints: {', '.join(DESCRIPTORS[garment])})"
            ]
    return []
