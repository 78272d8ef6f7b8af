"""make_planner: a planner by name, for `clasp plan`, `clasp run`, `clasp execute` and `clasp bench`
(--planner NAME).

The one place a planner is registered: PLANNER_FACTORIES maps its name to its entry (a one-line summary
for --help and a function that builds it from keyword options, importing the planner only then). The
command line's choices (commands/_choices.PlannerName), its help and its did-you-mean are built from it,
and importing this module imports no planner (`clasp --help` stays fast).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from clasp_cli.planning.base import Planner


class PlannerEntry:
    """A registered planner. (A plain class, not a dataclass: this module is read at every start.)"""

    __slots__ = ("build", "name", "summary")

    def __init__(self, name: str, summary: str, build: Callable[..., Planner]):
        self.name = name
        self.summary = summary  # a few words for --planner's help
        self.build = build  # keyword options (None values already dropped) -> the planner


def _embedded(**options: Any) -> Planner:
    """embed (bool: sentence-embedding retrieval, needs the [embed] extra), embed_threshold,
    camera_width_m, lenient."""
    from clasp_cli.planning.embedded.planner import EmbeddedPlanner

    similarity = None
    threshold = options.pop("embed_threshold", None)
    if options.pop("embed", False):
        from clasp_cli.planning.embedded.embedding import EmbeddingSimilarity, available

        if not available():
            raise ValueError("embed=True needs the optional extra: pip install 'clasp-cloth[embed]'")
        similarity = EmbeddingSimilarity(**({"threshold": threshold} if threshold is not None else {}))
    return EmbeddedPlanner(similarity=similarity, **options)


def _llm(**options: Any) -> Planner:
    """url (or llm_url), model, constrain, server, strict, max_repairs, reasoning, timeout_s, retries,
    budget_s, backoff_s, temperature, examples, seed (see LLMPlanner; the key comes from the
    environment only)."""
    from clasp_cli.planning.llm.planner import LLMPlanner

    if "llm_url" in options:  # the spelling of the command line's option
        options["url"] = options.pop("llm_url")
    return LLMPlanner(**options)


PLANNER_FACTORIES: dict[str, PlannerEntry] = {
    e.name: e
    for e in (
        PlannerEntry("embedded", "offline rules over the task library", _embedded),
        PlannerEntry("llm", "a language model behind an OpenAI-compatible server", _llm),
    )
}
PLANNERS: tuple[str, ...] = tuple(PLANNER_FACTORIES)
DEFAULT_PLANNER = PLANNERS[0]


def planner_help() -> str:
    """--planner's help: each planner and what it is."""
    default = {DEFAULT_PLANNER: " (the default)"}
    parts = [f"{e.name}: {e.summary}{default.get(e.name, '')}" for e in PLANNER_FACTORIES.values()]
    return "; ".join(parts) + "."


def unknown_planner(name: str) -> str:
    """The message for a planner name nobody registered: a did-you-mean, and the choices."""
    import difflib

    guess = difflib.get_close_matches(name, PLANNERS, n=1)
    hint = f"; did you mean {guess[0]!r}?" if guess else ""
    return f"unknown planner {name!r}{hint} (choose one of: {', '.join(PLANNERS)})"


def make_planner(name: str = DEFAULT_PLANNER, **options: Any) -> Planner:
    """A planner by name; options go to its constructor (None values mean "use the default")."""
    entry = PLANNER_FACTORIES.get(name)
    if entry is None:
        raise ValueError(unknown_planner(name))
    return entry.build(**{k: v for k, v in options.items() if v is not None})
