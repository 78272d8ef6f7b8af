"""make_planner: a planner by name, for `clasp plan` and `clasp run` (--planner embedded|llm)."""

from __future__ import annotations

from typing import Any

from clasp_cli.planning.base import Planner

PLANNERS: tuple[str, ...] = ("embedded", "llm")


def make_planner(name: str = "embedded", **options: Any) -> Planner:
    """A planner by name; options go to its constructor (None values mean "use the default").

    embedded: embed (bool: sentence-embedding retrieval, needs the [embed] extra), embed_threshold,
    camera_width_m. llm: url (or llm_url), model, constrain, max_repairs, reasoning, timeout_s, retries,
    backoff_s, temperature, examples, seed (see LLMPlanner; the API key comes from the environment only).
    """
    options = {k: v for k, v in options.items() if v is not None}
    if name == "embedded":
        from clasp_cli.planning.embedded import EmbeddedPlanner

        similarity = None
        threshold = options.pop("embed_threshold", None)
        if options.pop("embed", False):
            from clasp_cli.planning.embedding import EmbeddingSimilarity, available

            if not available():
                raise ValueError("embed=True needs the optional extra: pip install 'clasp-cloth[embed]'")

            similarity = EmbeddingSimilarity(**({"threshold": threshold} if threshold is not None else {}))
        return EmbeddedPlanner(similarity=similarity, **options)
    if name == "llm":
        from clasp_cli.planning.llm import LLMPlanner

        if "llm_url" in options:  # the spelling of `clasp run`'s option
            options["url"] = options.pop("llm_url")
        return LLMPlanner(**options)
    raise ValueError(f"unknown planner {name!r}; choose one of: {', '.join(PLANNERS)}")
